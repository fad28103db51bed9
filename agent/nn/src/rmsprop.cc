#include "svc/nn/rmsprop.h"

#include <algorithm>

namespace svc::nn {

void RmsProp::step(const std::vector<Parameter>& params) {
  make_averages(params);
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

void RmsProp::make_averages(const std::vector<Parameter>& params) {
  if (v_.empty())
    for (const auto& p : params) v_.push_back(Matrix::Zero(p.value->rows(), p.value->cols()));
}

namespace {

// Entries per pass of the fused step: gradient, average and value of a block stay in L1.
// A multiple of every packet size, so blocks split the vectorised loop where it splits
// anyway and each entry takes the instructions step() gives it.
constexpr Eigen::Index kBlock = 1024;

using Column = Eigen::Map<Eigen::Matrix<Scalar, Eigen::Dynamic, 1>>;

}  // namespace

void RmsProp::step_part(const std::vector<Parameter>& params, std::size_t first, std::size_t last,
                        Scalar grad_scale) {
  const auto a = static_cast<Scalar>(options_.alpha);
  const auto lr = static_cast<Scalar>(options_.learning_rate);
  const auto eps = static_cast<Scalar>(options_.epsilon);
  for (std::size_t i = first; i < last; ++i) {
    Matrix& gm = *params[i].grad;
    const Eigen::Index size = gm.size();
    for (Eigen::Index s = 0; s < size; s += kBlock) {
      const Eigen::Index n = std::min(kBlock, size - s);
      Column g(gm.data() + s, n), v(v_[i].data() + s, n), p(params[i].value->data() + s, n);
      // The expressions of clip_grad_norm() and step(), on a block.
      if (grad_scale != Scalar(1)) g *= grad_scale;
      v = a * v + (Scalar(1) - a) * g.cwiseProduct(g);
      p.array() -= lr * g.array() / (v.array().sqrt() + eps);
      g.setZero();
    }
  }
}

}  // namespace svc::nn
