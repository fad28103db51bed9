#include "svc/nn/relu.h"

#include <stdexcept>

namespace svc::nn {

Matrix ReLU::forward(const Matrix& x, Mode mode) {
  keep_for_backward(x, mode);
  return x.cwiseMax(Scalar(0));
}

void ReLU::keep_for_backward(const Matrix& x, Mode mode) {
  if (mode == Mode::kInference)
    input_.clear();
  else
    input_.save(x);
}

Matrix ReLU::backward(const Matrix& grad_out, bool need_input_grad) {
  if (!need_input_grad) return {};
  if (input_.cols() != grad_out.cols())
    throw std::logic_error("relu: backward() without a matching training or eval pass");
  return (input_.get().array() > Scalar(0)).select(grad_out, Scalar(0));
}

}  // namespace svc::nn
