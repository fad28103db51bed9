// PPO's losses against numbers worked out by hand and against finite differences, including
// samples whose ratio has left the clip range (where the surrogate's gradient must vanish).
#include "svc/nn/ppo_loss.h"

#include <catch2/catch.hpp>
#include <cmath>
#include <vector>

#include "gradient_check.h"
#include "svc/nn/softmax.h"

using namespace svc::nn;
using svc::nn::test::check_gradient;
using svc::nn::test::random_matrix;

TEST_CASE("Clipped surrogate: value and gradient worked out by hand") {
  // Two actions. Samples 0 and 1: p = (0.5, 0.5), action 0 had probability 0.4, so r = 1.25.
  // Sample 2: p = (0.75, 0.25), action 1 had probability 0.25, so r = 1.
  Matrix logits(2, 3);
  logits << 0, 0, std::log(3.0), 0, 0, 0;
  const std::vector<std::uint8_t> actions = {0, 0, 1};
  const std::vector<Scalar> old = {std::log(Scalar(0.4)), std::log(Scalar(0.4)),
                                   std::log(Scalar(0.25))};
  const std::vector<Scalar> adv = {2, -2, 1};
  const auto r = clipped_surrogate(logits, actions, old, adv, 0.2, 0.0);

  // Sample 0: A > 0 and r > 1.2: min(2.5, 2.4) = 2.4, the clipped constant: no gradient.
  // Sample 1: A < 0: min(-2.5, -2.4) = -2.5, unclipped: d/dz = r A (p - e_a) = -2.5 (-0.5, 0.5).
  // Sample 2: r = 1: d/dz = 1 * (0.75, 0.25 - 1).
  REQUIRE(r.loss == Approx((-2.4 + 2.5 - 1.0) / 3));
  Matrix expected(2, 3);
  expected << 0, 1.25, 0.75, 0, -1.25, -0.75;
  expected /= 3;
  REQUIRE(r.grad.isApprox(expected, 1e-12));
  REQUIRE(r.clip_fraction == Approx(2.0 / 3));
  REQUIRE(r.approx_kl == Approx(2 * (0.25 - std::log(1.25)) / 3));
  const double h2 = -(0.75 * std::log(0.75) + 0.25 * std::log(0.25));
  REQUIRE(r.entropy == Approx((2 * std::log(2.0) + h2) / 3));

  // The entropy bonus adds -coef * mean H and its gradient coef * p_i (log p_i + H) / n,
  // which is 0 where p is uniform (H at its maximum).
  const auto with_entropy = clipped_surrogate(logits, actions, old, adv, 0.2, 0.1);
  REQUIRE(with_entropy.loss == Approx(r.loss - 0.1 * r.entropy));
  REQUIRE(with_entropy.grad(0, 2) == Approx(r.grad(0, 2) + 0.1 * 0.75 * (std::log(0.75) + h2) / 3));
  REQUIRE(with_entropy.grad(0, 0) == Approx(0).margin(1e-12));

  // At the first update of a rollout the ratio is 1 and the surrogate's gradient is the
  // policy gradient's: -A grad log pi.
  const std::vector<Scalar> same = {std::log(Scalar(0.5)), std::log(Scalar(0.5)),
                                    std::log(Scalar(0.25))};
  const auto first = clipped_surrogate(logits, actions, same, adv, 0.2, 0.0);
  Matrix pg(2, 3);
  pg << 2 * -0.5, -2 * -0.5, 0.75, 2 * 0.5, -2 * 0.5, -0.75;
  REQUIRE(first.grad.isApprox(pg / 3, 1e-12));
  REQUIRE(first.clip_fraction == 0);
  REQUIRE(first.approx_kl == Approx(0).margin(1e-12));
}

TEST_CASE("Clipped surrogate: gradient against finite differences, clipped samples flat") {
  Rng rng(11);
  const int n = 8;
  Matrix logits = random_matrix(5, n, rng, 2.0);
  const Matrix log_p = log_softmax_columns(logits);
  const std::vector<std::uint8_t> actions = {0, 4, 2, 2, 1, 3, 0, 1};
  // log r per sample: inside the range (0, 3, 6, 7) or well outside it (1, 2, 4, 5).
  const std::vector<double> log_ratio = {0.05, 0.5, -0.5, -0.1, 0.5, -0.5, 0.0, 0.15};
  const std::vector<Scalar> adv = {1.5, 0.8, -1.2, 0.6, -0.9, 2.0, -0.7, 1.1};
  std::vector<Scalar> old(n);
  for (int j = 0; j < n; ++j) old[j] = static_cast<Scalar>(log_p(actions[j], j) - log_ratio[j]);

  const auto r = clipped_surrogate(logits, actions, old, adv, 0.2, 0.0);
  REQUIRE(r.clip_fraction == Approx(4.0 / n));
  // Samples 1 (A > 0, r > 1.2) and 2 (A < 0, r < 0.8) are clipped: gradient 0. Samples 4
  // (A < 0, r > 1.2) and 5 (A > 0, r < 0.8) are outside the range but unclipped by min().
  for (int j : {1, 2}) REQUIRE(r.grad.col(j).isZero(0));
  for (int j : {0, 3, 4, 5, 6, 7}) REQUIRE(r.grad.col(j).norm() > 1e-3);
  check_gradient("clipped surrogate", logits, r.grad,
                 [&] { return clipped_surrogate(logits, actions, old, adv, 0.2, 0.0).loss; });

  const auto e = clipped_surrogate(logits, actions, old, adv, 0.2, 0.05);
  check_gradient("clipped surrogate with entropy", logits, e.grad,
                 [&] { return clipped_surrogate(logits, actions, old, adv, 0.2, 0.05).loss; });
}

TEST_CASE("Clipped surrogate refuses mismatched sizes, bad actions and a non-positive clip") {
  const Matrix logits = Matrix::Zero(3, 2);
  const std::vector<std::uint8_t> actions = {0, 1}, bad_action = {0, 3};
  const std::vector<Scalar> two = {0, 0}, one = {0};
  REQUIRE_THROWS_AS(clipped_surrogate(logits, actions, one, two, 0.2, 0), std::invalid_argument);
  REQUIRE_THROWS_AS(clipped_surrogate(logits, actions, two, one, 0.2, 0), std::invalid_argument);
  REQUIRE_THROWS_AS(clipped_surrogate(logits, bad_action, two, two, 0.2, 0), std::invalid_argument);
  REQUIRE_THROWS_AS(clipped_surrogate(logits, actions, two, two, 0.0, 0), std::invalid_argument);
}

TEST_CASE("Clipped value loss: value and gradient by hand and by finite differences") {
  Matrix v(1, 3);
  v << 1, 3, 0;
  const std::vector<Scalar> old = {0, 0, 0}, returns = {2, 0, 0.5};
  // Sample 0: v_clipped = 0.5, error 2.25 > 1: the constant wins, no gradient.
  // Sample 1: v_clipped = 0.5, error 0.25 < 9: the plain error, gradient 2 * 3.
  // Sample 2: inside the range, both errors 0.25, gradient 2 * -0.5.
  const auto r = clipped_value_loss(v, old, returns, 0.5);
  REQUIRE(r.loss == Approx((2.25 + 9 + 0.25) / 3));
  Matrix expected(1, 3);
  expected << 0, 6, -1;
  REQUIRE(r.grad.isApprox(expected / 3, 1e-12));

  // clip <= 0: the plain squared error, the same as mse().
  const auto plain = clipped_value_loss(v, old, returns, 0.0);
  const Matrix target = Eigen::Map<const Matrix>(returns.data(), 1, 3);
  REQUIRE(plain.loss == Approx(mse(v, target).loss));
  REQUIRE(plain.grad.isApprox(mse(v, target).grad, 1e-12));

  Rng rng(12);
  Matrix x = random_matrix(1, 10, rng, 2.0);
  const Matrix o = random_matrix(1, 10, rng, 2.0), t = random_matrix(1, 10, rng, 2.0);
  const std::vector<Scalar> ov(o.data(), o.data() + 10), tv(t.data(), t.data() + 10);
  const auto g = clipped_value_loss(x, ov, tv, 0.3);
  REQUIRE((g.grad.array() == 0).count() > 0);  // some samples' clipped error wins
  check_gradient("clipped value loss", x, g.grad,
                 [&] { return clipped_value_loss(x, ov, tv, 0.3).loss; });
  REQUIRE_THROWS_AS(clipped_value_loss(x, std::span<const Scalar>(ov).first(9), tv, 0.3),
                    std::invalid_argument);
}

// Masked moves (logit -1e9, svc/agent/action_mask.h) in PPO's surrogate: the loss, the
// ratio's statistics and the gradient are those of the policy over the moves left, and a
// blocked move's logit gets no gradient (below 1e-30).
TEST_CASE("Clipped surrogate with masked (-1e9) logits is the surrogate over the moves left") {
  Rng rng(5);
  const Matrix free = random_matrix(2, 6, rng, 2.0);  // moves 1 and 3 of five
  Matrix masked = Matrix::Constant(5, 6, static_cast<Scalar>(-1e9));
  masked.row(1) = free.row(0);
  masked.row(3) = free.row(1);
  const std::vector<std::uint8_t> masked_actions = {1, 3, 3, 1, 3, 1},
                                  free_actions = {0, 1, 1, 0, 1, 0};
  const Matrix log_p = log_softmax_columns(free);
  const std::vector<double> log_ratio = {0.05, 0.5, -0.5, -0.1, 0.0, 0.3};
  const std::vector<Scalar> adv = {1.5, 0.8, -1.2, 0.6, -0.9, -2.0};
  std::vector<Scalar> old(6);
  for (int j = 0; j < 6; ++j)
    old[j] = static_cast<Scalar>(log_p(free_actions[j], j) - log_ratio[j]);
  const auto m = clipped_surrogate(masked, masked_actions, old, adv, 0.2, 0.01);
  const auto f = clipped_surrogate(free, free_actions, old, adv, 0.2, 0.01);
  REQUIRE(std::isfinite(m.loss));
  REQUIRE(m.loss == Approx(f.loss));
  REQUIRE(m.clip_fraction == f.clip_fraction);
  REQUIRE(m.approx_kl == Approx(f.approx_kl));
  REQUIRE(m.entropy == Approx(f.entropy));
  for (int a : {0, 2, 4}) REQUIRE(m.grad.row(a).cwiseAbs().maxCoeff() < 1e-30);
  REQUIRE(m.grad.row(1).isApprox(f.grad.row(0), 1e-10));
  REQUIRE(m.grad.row(3).isApprox(f.grad.row(1), 1e-10));
}
