#include "svc/nn/adam.h"

#include <algorithm>
#include <cmath>
#include <iterator>

namespace svc::nn {

Adam::StepSizes Adam::step_sizes() const {
  const double t = static_cast<double>(steps_);
  // Bias correction folded into the step size, as in the paper's Algorithm 1 (last lines).
  const double correction = std::sqrt(1.0 - std::pow(options_.beta2, t));
  return {static_cast<Scalar>(options_.learning_rate * correction /
                              (1.0 - std::pow(options_.beta1, t))),
          static_cast<Scalar>(options_.epsilon * correction)};
}

void Adam::step(const std::vector<Parameter>& params) {
  make_averages(params);
  ++steps_;
  const auto b1 = static_cast<Scalar>(options_.beta1), b2 = static_cast<Scalar>(options_.beta2);
  const auto [lr, eps] = step_sizes();
  for (std::size_t i = 0; i < params.size(); ++i) {
    const Matrix& g = *params[i].grad;
    m_[i] = b1 * m_[i] + (Scalar(1) - b1) * g;
    v_[i] = b2 * v_[i] + (Scalar(1) - b2) * g.cwiseProduct(g);
    params[i].value->array() -= lr * m_[i].array() / (v_[i].array().sqrt() + eps);
  }
}

void Adam::make_averages(const std::vector<Parameter>& params) {
  if (!m_.empty()) return;
  for (const auto& p : params) {
    m_.push_back(Matrix::Zero(p.value->rows(), p.value->cols()));
    v_.push_back(Matrix::Zero(p.value->rows(), p.value->cols()));
  }
}

namespace {

// As RmsProp::step_part's: a block of gradient, moments and value stays in L1, and splits
// the vectorised loop where it splits anyway.
constexpr Eigen::Index kBlock = 1024;

using Column = Eigen::Map<Eigen::Matrix<Scalar, Eigen::Dynamic, 1>>;

}  // namespace

void Adam::step_part(const std::vector<Parameter>& params, std::size_t first, std::size_t last,
                     Scalar grad_scale) {
  const auto b1 = static_cast<Scalar>(options_.beta1), b2 = static_cast<Scalar>(options_.beta2);
  const auto [lr, eps] = step_sizes();
  for (std::size_t i = first; i < last; ++i) {
    Matrix& gm = *params[i].grad;
    const Eigen::Index size = gm.size();
    for (Eigen::Index s = 0; s < size; s += kBlock) {
      const Eigen::Index n = std::min(kBlock, size - s);
      Column g(gm.data() + s, n), m(m_[i].data() + s, n), v(v_[i].data() + s, n),
          p(params[i].value->data() + s, n);
      // The expressions of clip_grad_norm() and step(), on a block.
      if (grad_scale != Scalar(1)) g *= grad_scale;
      m = b1 * m + (Scalar(1) - b1) * g;
      v = b2 * v + (Scalar(1) - b2) * g.cwiseProduct(g);
      p.array() -= lr * m.array() / (v.array().sqrt() + eps);
      g.setZero();
    }
  }
}

std::vector<Matrix> Adam::averages() const {
  std::vector<Matrix> all = m_;
  all.insert(all.end(), v_.begin(), v_.end());
  return all;
}

void Adam::set_averages(std::vector<Matrix> averages) {
  const auto half = static_cast<std::ptrdiff_t>(averages.size() / 2);
  m_.assign(std::make_move_iterator(averages.begin()),
            std::make_move_iterator(averages.begin() + half));
  v_.assign(std::make_move_iterator(averages.begin() + half),
            std::make_move_iterator(averages.end()));
}

}  // namespace svc::nn
