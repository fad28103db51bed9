#include "svc/nn/sigmoid.h"

namespace svc::nn {

Matrix Sigmoid::forward(const Matrix& x, Mode) {
  output_ = (Scalar(1) + (-x.array()).exp()).inverse().matrix();
  return output_;
}

Matrix Sigmoid::backward(const Matrix& grad_out, bool need_input_grad) {
  if (!need_input_grad) return {};
  return (grad_out.array() * output_.array() * (Scalar(1) - output_.array())).matrix();
}

}  // namespace svc::nn
