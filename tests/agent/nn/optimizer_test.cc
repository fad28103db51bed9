// Optimisers on f(x) = 0.5 * sum(a_i (x_i - c_i)^2): first steps against hand-computed
// values, then convergence to c.
#include <catch2/catch.hpp>
#include <cmath>

#include "svc/nn/adam.h"
#include "svc/nn/gradient.h"
#include "svc/nn/init.h"
#include "svc/nn/rmsprop.h"
#include "svc/nn/rng.h"

using namespace svc::nn;

namespace {

struct Quadratic {
  Matrix x = Matrix::Zero(3, 1), grad = Matrix::Zero(3, 1);
  Matrix a{{1.0}, {10.0}, {0.1}}, c{{1.0}, {-2.0}, {3.0}};
  std::vector<Parameter> params() { return {{"x", &x, &grad}}; }
  void compute_grad() { grad = a.cwiseProduct(x - c); }
};

}  // namespace

TEST_CASE("Adam: first step is lr * sign(g), then converges") {
  Quadratic q;
  Adam adam({.learning_rate = 0.1});
  q.compute_grad();
  adam.step(q.params());
  // m_hat = g, v_hat = g^2, so the step is lr * g / (|g| + eps) = lr * sign(g).
  REQUIRE(q.x(0) == Approx(0.1).epsilon(1e-6));
  REQUIRE(q.x(1) == Approx(-0.1).epsilon(1e-6));
  REQUIRE(q.x(2) == Approx(0.1).epsilon(1e-6));
  // Second step by hand for x0: g1 = 1*(0.1-1) = -0.9, g0 = -1.
  const double m = 0.9 * 0.1 * -1 + 0.1 * -0.9, v = 0.999 * 0.001 * 1 + 0.001 * 0.81;
  const double m_hat = m / (1 - 0.81), v_hat = v / (1 - 0.999 * 0.999);
  const double expected = 0.1 - 0.1 * m_hat / (std::sqrt(v_hat) + 1e-8);
  q.compute_grad();
  adam.step(q.params());
  REQUIRE(q.x(0) == Approx(expected).epsilon(1e-6));
  for (int i = 0; i < 3000; ++i) {
    q.compute_grad();
    adam.step(q.params());
  }
  REQUIRE((q.x - q.c).norm() < 1e-3);
}

TEST_CASE("RMSprop: first step matches PyTorch's formula, then converges") {
  Quadratic q;
  RmsProp rms({.learning_rate = 0.01, .alpha = 0.99, .epsilon = 1e-5});
  q.compute_grad();
  const Matrix g = q.grad;
  rms.step(q.params());
  for (int i = 0; i < 3; ++i) {
    const double v = 0.01 * g(i) * g(i);
    REQUIRE(q.x(i) == Approx(-0.01 * g(i) / (std::sqrt(v) + 1e-5)).epsilon(1e-6));
  }
  for (int i = 0; i < 5000; ++i) {
    q.compute_grad();
    rms.step(q.params());
  }
  // RMSprop with a constant step oscillates within about lr of the minimum.
  REQUIRE((q.x - q.c).norm() < 0.05);
}

TEST_CASE("Global gradient-norm clipping scales all gradients by one factor") {
  Matrix a = Matrix::Zero(2, 1), ga(2, 1), b = Matrix::Zero(1, 1), gb(1, 1);
  ga << 3, 0;
  gb << 4;
  std::vector<Parameter> params = {{"a", &a, &ga}, {"b", &b, &gb}};
  REQUIRE(clip_grad_norm(params, 10.0) == Approx(5.0));
  REQUIRE(ga(0) == Approx(3.0));
  REQUIRE(clip_grad_norm(params, 0.5) == Approx(5.0));
  REQUIRE(ga(0) == Approx(0.3));
  REQUIRE(gb(0) == Approx(0.4));
}

TEST_CASE("Soft update moves the target by tau towards the source") {
  Matrix t = Matrix::Constant(2, 2, 1.0), s = Matrix::Constant(2, 2, 3.0), g(2, 2);
  soft_update({{"t", &t, &g}}, {{"s", &s, &g}}, 0.25);
  REQUIRE(t(1, 1) == Approx(1.5));
  Matrix wrong(3, 1);
  REQUIRE_THROWS_AS(soft_update({{"t", &t, &g}}, {{"s", &wrong, &g}}, 0.1), std::invalid_argument);
}

// The learners step with clip_and_step (one fused pass); their checkpoints must stay those of
// clip_grad_norm() + step(), so the two must agree bit for bit, over blocks and their ends.
template <class Opt, class Options>
void fused_step_matches(const Options& options, double max_norm) {
  Opt a(options), b(options);
  Rng rng(7);
  const int sizes[][2] = {{37, 41}, {1024, 1}, {3, 1}, {1, 1}};
  std::vector<Matrix> xa, ga, xb, gb;
  for (const auto& s : sizes) {
    xa.push_back(Matrix::Zero(s[0], s[1]));
    initialize(xa.back(), Init::kHeNormal, rng);
    xb.push_back(xa.back());
    ga.push_back(Matrix::Zero(s[0], s[1]));
    gb.push_back(Matrix::Zero(s[0], s[1]));
  }
  std::vector<Parameter> pa, pb;
  for (std::size_t i = 0; i < xa.size(); ++i) {
    pa.push_back({"p", &xa[i], &ga[i]});
    pb.push_back({"p", &xb[i], &gb[i]});
  }
  for (int step = 0; step < 5; ++step) {
    for (std::size_t i = 0; i < xa.size(); ++i) {
      initialize(ga[i], Init::kHeNormal, rng);
      ga[i] *= static_cast<Scalar>(step + 1);
      gb[i] = ga[i];
    }
    const double norm = clip_grad_norm(pa, max_norm);
    a.step(pa);
    REQUIRE(clip_and_step(b, pb, max_norm) == norm);
    for (std::size_t i = 0; i < xa.size(); ++i) {
      REQUIRE(xb[i] == xa[i]);
      REQUIRE(gb[i].isZero(0));
    }
  }
  REQUIRE(b.steps() == a.steps());
  const auto ma = a.averages(), mb = b.averages();
  REQUIRE(ma.size() == mb.size());
  for (std::size_t i = 0; i < ma.size(); ++i) REQUIRE(mb[i] == ma[i]);
}

TEST_CASE(
    "clip_and_step takes clip_grad_norm() and step()'s step bit for bit, zeroing the gradients") {
  SECTION("RMSprop, clipped") {
    fused_step_matches<RmsProp>(RmsPropOptions{}, 0.5);
  }
  SECTION("RMSprop, not clipped") {
    fused_step_matches<RmsProp>(RmsPropOptions{}, 1e9);
  }
  SECTION("Adam, clipped") {
    fused_step_matches<Adam>(AdamOptions{}, 0.5);
  }
  SECTION("Adam, not clipped") {
    fused_step_matches<Adam>(AdamOptions{}, 1e9);
  }
}
