// Optimisers on f(x) = 0.5 * sum(a_i (x_i - c_i)^2): first steps against hand-computed
// values, then convergence to c.
#include <catch2/catch.hpp>
#include <cmath>

#include "svc/nn/adam.h"
#include "svc/nn/gradient.h"
#include "svc/nn/rmsprop.h"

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
