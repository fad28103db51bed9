#include "svc/nn/softmax.h"

namespace svc::nn {

Matrix softmax_columns(const Matrix& logits) {
  // Subtracting each column's maximum keeps exp() from overflowing; the result is the same.
  Matrix e = (logits.rowwise() - logits.colwise().maxCoeff()).array().exp().matrix();
  const auto sums = e.colwise().sum().eval();
  for (Eigen::Index j = 0; j < e.cols(); ++j) e.col(j) /= sums(j);
  return e;
}

Matrix log_softmax_columns(const Matrix& logits) {
  Matrix shifted = logits.rowwise() - logits.colwise().maxCoeff();
  const auto log_sum = shifted.array().exp().colwise().sum().log().eval();
  shifted.rowwise() -= log_sum.matrix();
  return shifted;
}

Matrix Softmax::forward(const Matrix& x, Mode) {
  output_ = softmax_columns(x);
  return output_;
}

Matrix Softmax::backward(const Matrix& grad_out, bool need_input_grad) {
  if (!need_input_grad) return {};
  // dx_j = y_j * (g_j - sum_k g_k y_k) per column: the Jacobian diag(y) - y y^T applied to g.
  const auto dots = (grad_out.array() * output_.array()).colwise().sum().eval();
  Matrix g = grad_out;
  g.rowwise() -= dots.matrix();
  return (g.array() * output_.array()).matrix();
}

}  // namespace svc::nn
