#include <catch2/catch.hpp>
#include <cmath>
#include <vector>

#include "gradient_check.h"
#include "svc/nn/mse.h"
#include "svc/nn/policy_gradient.h"
#include "svc/nn/softmax.h"

using namespace svc::nn;
using svc::nn::test::check_gradient;
using svc::nn::test::random_matrix;

TEST_CASE("MSE value and gradient") {
  Matrix p(2, 2), t(2, 2);
  p << 1, 2, 3, 4;
  t << 0, 2, 5, 4;
  const auto r = mse(p, t);
  REQUIRE(r.loss == Approx((1.0 + 4.0) / 4));
  Rng rng(1);
  Matrix x = random_matrix(3, 5, rng);
  const Matrix target = random_matrix(3, 5, rng);
  const auto g = mse(x, target);
  check_gradient("mse", x, g.grad, [&] { return mse(x, target).loss; });
}

TEST_CASE("Policy-gradient loss: value, entropy and gradient") {
  Rng rng(2);
  Matrix logits = random_matrix(5, 6, rng, 2.0);
  const std::vector<std::uint8_t> actions = {0, 4, 2, 2, 1, 3};
  const std::vector<Scalar> adv = {1.5, -0.5, 2.0, 0.0, -1.0, 0.7};
  const double beta = 0.05;
  const auto r = policy_gradient(logits, actions, adv, beta);

  const Matrix p = softmax_columns(logits);
  double expected = 0, h_mean = 0;
  for (int j = 0; j < 6; ++j) {
    double h = 0;
    for (int i = 0; i < 5; ++i) h -= p(i, j) * std::log(p(i, j));
    expected += -std::log(p(actions[j], j)) * adv[j] - beta * h;
    h_mean += h;
  }
  REQUIRE(r.loss == Approx(expected / 6));
  REQUIRE(r.entropy == Approx(h_mean / 6));
  check_gradient("policy gradient", logits, r.grad,
                 [&] { return policy_gradient(logits, actions, adv, beta).loss; });
}

TEST_CASE("Policy-gradient loss stays finite for a near-deterministic policy") {
  Matrix logits = Matrix::Zero(5, 1);
  logits(0, 0) = 200.0;
  const std::vector<std::uint8_t> actions = {3};
  const std::vector<Scalar> adv = {1.0};
  const auto r = policy_gradient(logits, actions, adv, 0.01);
  REQUIRE(std::isfinite(r.loss));
  REQUIRE(r.grad.allFinite());
}

// A wall mask sets a blocked move's logit to -1e9 (svc/agent/action_mask.h). The loss must
// then be the one of the policy over the moves left: the blocked move has probability 0, adds
// nothing to the entropy, and gets no gradient (below 1e-30), however large the advantage.
TEST_CASE("Policy-gradient loss with masked (-1e9) logits is the loss over the moves left") {
  Rng rng(3);
  const Matrix free = random_matrix(3, 4, rng, 2.0);  // moves 0, 2 and 4 of five
  Matrix masked = Matrix::Constant(5, 4, static_cast<Scalar>(-1e9));
  for (int j = 0; j < 4; ++j) {
    masked(0, j) = free(0, j);
    masked(2, j) = free(1, j);
    masked(4, j) = free(2, j);
  }
  const std::vector<std::uint8_t> masked_actions = {0, 4, 2, 4}, free_actions = {0, 2, 1, 2};
  const std::vector<Scalar> adv = {1.5, -3.0, 0.5, 2.0};
  const auto m = policy_gradient(masked, masked_actions, adv, 0.05);
  const auto f = policy_gradient(free, free_actions, adv, 0.05);
  REQUIRE(std::isfinite(m.loss));
  REQUIRE(m.loss == Approx(f.loss));
  REQUIRE(m.entropy == Approx(f.entropy));
  for (int j = 0; j < 4; ++j) {
    REQUIRE(std::abs(m.grad(1, j)) < 1e-30);
    REQUIRE(std::abs(m.grad(3, j)) < 1e-30);
    REQUIRE(m.grad(0, j) == Approx(f.grad(0, j)).margin(1e-12));
    REQUIRE(m.grad(2, j) == Approx(f.grad(1, j)).margin(1e-12));
    REQUIRE(m.grad(4, j) == Approx(f.grad(2, j)).margin(1e-12));
  }
}
