#include "svc/nn/dense.h"

#include <stdexcept>

namespace svc::nn {

Dense::Dense(int inputs, int outputs, Init init, Rng& rng)
    : weight_(outputs, inputs),
      bias_(Matrix::Zero(outputs, 1)),
      weight_grad_(Matrix::Zero(outputs, inputs)),
      bias_grad_(Matrix::Zero(outputs, 1)) {
  if (inputs < 1 || outputs < 1) throw std::invalid_argument("dense: sizes must be positive");
  initialize(weight_, init, rng);
}

Matrix Dense::forward(const Matrix& x, Mode) {
  if (x.rows() != weight_.cols())
    throw std::invalid_argument("dense: input has " + std::to_string(x.rows()) +
                                " rows, expected " + std::to_string(weight_.cols()));
  input_ = x;
  Matrix y = weight_ * x;
  y.colwise() += bias_.col(0);
  return y;
}

Matrix Dense::backward(const Matrix& grad_out, bool need_input_grad) {
  weight_grad_.noalias() += grad_out * input_.transpose();
  bias_grad_ += grad_out.rowwise().sum();
  if (!need_input_grad) return {};
  return weight_.transpose() * grad_out;
}

std::vector<Parameter> Dense::parameters() {
  return {{"weight", &weight_, &weight_grad_}, {"bias", &bias_, &bias_grad_}};
}

std::string Dense::describe() const {
  return "dense(" + std::to_string(weight_.cols()) + "," + std::to_string(weight_.rows()) + ")";
}

}  // namespace svc::nn
