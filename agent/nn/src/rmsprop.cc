#include "svc/nn/rmsprop.h"

namespace svc::nn {

void RmsProp::step(const std::vector<Parameter>& params) {
  if (v_.empty())
    for (const auto& p : params) v_.push_back(Matrix::Zero(p.value->rows(), p.value->cols()));
  ++steps_;
  const auto a = static_cast<Scalar>(options_.alpha);
  const auto lr = static_cast<Scalar>(options_.learning_rate);
  const auto eps = static_cast<Scalar>(options_.epsilon);
  for (std::size_t i = 0; i < params.size(); ++i) {
    const Matrix& g = *params[i].grad;
    v_[i] = a * v_[i] + (Scalar(1) - a) * g.cwiseProduct(g);
    params[i].value->array() -= lr * g.array() / (v_[i].array().sqrt() + eps);
  }
}

}  // namespace svc::nn
