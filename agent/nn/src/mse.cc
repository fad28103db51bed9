#include "svc/nn/mse.h"

#include <stdexcept>

namespace svc::nn {

LossResult mse(const Matrix& prediction, const Matrix& target) {
  if (prediction.rows() != target.rows() || prediction.cols() != target.cols())
    throw std::invalid_argument("mse: prediction and target differ in shape");
  const auto n = static_cast<double>(prediction.size());
  Matrix diff = prediction - target;
  LossResult r;
  r.loss = static_cast<double>(diff.squaredNorm()) / n;
  r.grad = diff * static_cast<Scalar>(2.0 / n);
  return r;
}

}  // namespace svc::nn
