// Every layer's backward() against finite differences of a random linear read-out of its
// forward(): loss = sum(R .* layer(x)), so d loss / d output = R.
#include <catch2/catch.hpp>

#include "gradient_check.h"
#include "svc/nn/dense.h"
#include "svc/nn/dropout.h"
#include "svc/nn/relu.h"
#include "svc/nn/sigmoid.h"
#include "svc/nn/softmax.h"

using namespace svc::nn;
using svc::nn::test::check_gradient;
using svc::nn::test::random_matrix;

namespace {

void check_layer(
    const std::string& name, Layer& layer, Matrix x, Mode mode,
    const std::function<void()>& before_forward = [] {}) {
  Rng rng(99);
  before_forward();
  const Matrix y = layer.forward(x, mode);
  const Matrix r = random_matrix(y.rows(), y.cols(), rng);
  for (auto& p : layer.parameters()) p.grad->setZero();
  const Matrix dx = layer.backward(r);
  auto loss = [&] {
    before_forward();
    return static_cast<double>((layer.forward(x, mode).array() * r.array()).sum());
  };
  check_gradient(name + " input", x, dx, loss);
  for (auto& p : layer.parameters()) {
    const Matrix analytic = *p.grad;
    check_gradient(name + " " + p.name, *p.value, analytic, loss);
  }
}

}  // namespace

TEST_CASE("Dense gradients") {
  Rng rng(1);
  Dense dense(7, 5, Init::kGlorotUniform, rng);
  dense.bias() = random_matrix(5, 1, rng);
  check_layer("dense", dense, random_matrix(7, 4, rng), Mode::kTrain);
}

TEST_CASE("Dense backward accumulates over calls until zeroed") {
  Rng rng(2);
  Dense dense(3, 2, Init::kGlorotUniform, rng);
  const Matrix x = random_matrix(3, 4, rng), g = random_matrix(2, 4, rng);
  dense.forward(x, Mode::kTrain);
  dense.backward(g);
  const Matrix once = *dense.parameters()[0].grad;
  dense.backward(g);
  REQUIRE((*dense.parameters()[0].grad - 2 * once).norm() < 1e-12);
}

TEST_CASE("ReLU gradients") {
  Rng rng(3);
  ReLU relu;
  // Keep inputs away from the kink at 0, where the derivative is undefined.
  Matrix x = random_matrix(6, 5, rng);
  for (Eigen::Index i = 0; i < x.size(); ++i)
    if (std::abs(x.data()[i]) < 0.05) x.data()[i] = 0.3;
  check_layer("relu", relu, x, Mode::kTrain);
}

TEST_CASE("Sigmoid gradients") {
  Rng rng(4);
  Sigmoid s;
  check_layer("sigmoid", s, random_matrix(6, 5, rng, 3.0), Mode::kTrain);
}

TEST_CASE("Softmax gradients and columns sum to one") {
  Rng rng(5);
  Softmax s;
  const Matrix x = random_matrix(5, 7, rng, 4.0);
  const Matrix y = s.forward(x, Mode::kEval);
  for (Eigen::Index j = 0; j < y.cols(); ++j) REQUIRE(std::abs(y.col(j).sum() - 1.0) < 1e-12);
  // Large logits must not overflow.
  Matrix big = Matrix::Constant(5, 1, 1000.0);
  big(2, 0) = 1001.0;
  REQUIRE(softmax_columns(big).allFinite());
  check_layer("softmax", s, x, Mode::kTrain);
}

TEST_CASE("Dropout: identity in eval, scaled mask in training, gradients through the mask") {
  Rng rng(6);
  Dropout d(0.4, 1234);
  const Matrix x = random_matrix(50, 40, rng);
  REQUIRE(d.forward(x, Mode::kEval) == x);
  const Matrix y = d.forward(x, Mode::kTrain);
  int zeros = 0;
  for (Eigen::Index i = 0; i < y.size(); ++i) {
    if (y.data()[i] == 0.0) {
      ++zeros;
    } else {
      REQUIRE(std::abs(y.data()[i] - x.data()[i] / 0.6) < 1e-12);
    }
  }
  REQUIRE(std::abs(zeros / 2000.0 - 0.4) < 0.05);
  // Same seed, same mask; a later draw differs.
  Dropout d2(0.4, 1234);
  REQUIRE(d2.forward(x, Mode::kTrain) == y);
  REQUIRE(d2.forward(x, Mode::kTrain) != y);
  check_layer("dropout", d, random_matrix(8, 6, rng), Mode::kTrain, [&] { d.reseed(77); });
}
