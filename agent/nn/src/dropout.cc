#include "svc/nn/dropout.h"

#include <cstdio>
#include <stdexcept>

namespace svc::nn {

Dropout::Dropout(double rate, std::uint64_t seed) : rate_(rate), rng_(seed) {
  if (!(rate >= 0.0 && rate < 1.0)) throw std::invalid_argument("dropout: rate must be in [0, 1)");
}

Matrix Dropout::forward(const Matrix& x, Mode mode) {
  if (mode != Mode::kTrain || rate_ == 0.0) {
    mask_.resize(0, 0);
    return x;
  }
  const auto keep = static_cast<Scalar>(1.0 / (1.0 - rate_));
  // Comparing 32 random bits with a threshold is exact and cheaper than a double per element.
  const auto threshold = static_cast<std::uint64_t>(rate_ * 4294967296.0);
  mask_.resize(x.rows(), x.cols());
  Scalar* m = mask_.data();
  const Eigen::Index n = mask_.size();
  for (Eigen::Index i = 0; i < n; i += 2) {
    const std::uint64_t bits = rng_.next_u64();
    m[i] = (bits & 0xFFFFFFFFu) < threshold ? Scalar(0) : keep;
    if (i + 1 < n) m[i + 1] = (bits >> 32) < threshold ? Scalar(0) : keep;
  }
  return (x.array() * mask_.array()).matrix();
}

Matrix Dropout::backward(const Matrix& grad_out, bool need_input_grad) {
  if (!need_input_grad) return {};
  if (mask_.size() == 0) return grad_out;
  return (grad_out.array() * mask_.array()).matrix();
}

std::string Dropout::describe() const {
  char buf[48];
  std::snprintf(buf, sizeof buf, "dropout(%g)", rate_);
  return buf;
}

}  // namespace svc::nn
