#include "svc/nn/relu.h"

namespace svc::nn {

Matrix ReLU::forward(const Matrix& x, Mode) {
  input_ = x;
  return x.cwiseMax(Scalar(0));
}

Matrix ReLU::backward(const Matrix& grad_out, bool need_input_grad) {
  if (!need_input_grad) return {};
  return (input_.array() > Scalar(0)).select(grad_out, Scalar(0));
}

}  // namespace svc::nn
