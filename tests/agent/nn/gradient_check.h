// Gradient checks for the network tests: central finite differences against an analytic
// gradient, element by element; and two networks' gradients, bit for bit.
#pragma once

#include <catch2/catch.hpp>
#include <cmath>
#include <functional>
#include <string>

#include "svc/nn/rng.h"
#include "svc/nn/scalar.h"
#include "svc/nn/sequential.h"

namespace svc::nn::test {

inline Matrix random_matrix(Eigen::Index rows, Eigen::Index cols, Rng& rng, double scale = 1.0) {
  Matrix m(rows, cols);
  for (Eigen::Index i = 0; i < m.size(); ++i)
    m.data()[i] = static_cast<Scalar>((2.0 * rng.uniform() - 1.0) * scale);
  return m;
}

// Checks d loss / d x == analytic, perturbing up to `max_checks` elements of x (all of them
// when x is small, a deterministic stride through it otherwise).
inline void check_gradient(const std::string& what, Matrix& x, const Matrix& analytic,
                           const std::function<double()>& loss, int max_checks = 200,
                           double h = 1e-6, double tolerance = 1e-5) {
  REQUIRE(analytic.rows() == x.rows());
  REQUIRE(analytic.cols() == x.cols());
  const Eigen::Index n = x.size();
  const Eigen::Index stride = std::max<Eigen::Index>(1, n / max_checks);
  for (Eigen::Index i = 0; i < n; i += stride) {
    const Scalar saved = x.data()[i];
    x.data()[i] = saved + h;
    const double up = loss();
    x.data()[i] = saved - h;
    const double down = loss();
    x.data()[i] = saved;
    const double numeric = (up - down) / (2 * h);
    const double exact = analytic.data()[i];
    const double err =
        std::abs(numeric - exact) / std::max(1.0, std::abs(numeric) + std::abs(exact));
    INFO(what << " element " << i << ": numeric " << numeric << " analytic " << exact);
    REQUIRE(err < tolerance);
  }
}

// Two networks of the same weights, each after its own forward pass over the same batch:
// backward(grad_out) from zeroed gradients gives both every parameter gradient bit for bit.
inline void require_same_gradients(Sequential& a, Sequential& b, const Matrix& grad_out) {
  a.zero_grad();
  b.zero_grad();
  a.backward(grad_out, false);
  b.backward(grad_out, false);
  const auto pa = a.parameters(), pb = b.parameters();
  REQUIRE(pa.size() == pb.size());
  for (std::size_t p = 0; p < pa.size(); ++p) {
    CAPTURE(pa[p].name);
    REQUIRE(*pa[p].grad == *pb[p].grad);
  }
}

}  // namespace svc::nn::test
