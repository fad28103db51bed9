#include "svc/nn/policy_gradient.h"

#include <cmath>
#include <stdexcept>

#include "svc/nn/softmax.h"

namespace svc::nn {

PolicyGradientResult policy_gradient(const Matrix& logits, std::span<const std::uint8_t> actions,
                                     std::span<const Scalar> advantages, double entropy_coef) {
  const Eigen::Index n = logits.cols();
  if (static_cast<Eigen::Index>(actions.size()) != n ||
      static_cast<Eigen::Index>(advantages.size()) != n)
    throw std::invalid_argument("policy_gradient: one action and one advantage per column");
  const Matrix log_p = log_softmax_columns(logits);
  const Matrix p = log_p.array().exp().matrix();

  PolicyGradientResult r;
  r.grad.resize(logits.rows(), n);
  const double inv_n = 1.0 / static_cast<double>(n);
  double loss = 0.0, entropy = 0.0;
  for (Eigen::Index j = 0; j < n; ++j) {
    const auto a = static_cast<Eigen::Index>(actions[j]);
    if (a >= logits.rows()) throw std::invalid_argument("policy_gradient: action out of range");
    const double adv = advantages[j];
    const double h = -(p.col(j).array() * log_p.col(j).array()).sum();
    loss += -static_cast<double>(log_p(a, j)) * adv - entropy_coef * h;
    entropy += h;
    for (Eigen::Index i = 0; i < logits.rows(); ++i) {
      const double pi = p(i, j);
      // d(-log p_a)/dz_i = p_i - [i == a];  d(-H)/dz_i = p_i (log p_i + H)
      double g = (pi - (i == a ? 1.0 : 0.0)) * adv + entropy_coef * pi * (log_p(i, j) + h);
      r.grad(i, j) = static_cast<Scalar>(g * inv_n);
    }
  }
  r.loss = loss * inv_n;
  r.entropy = entropy * inv_n;
  return r;
}

}  // namespace svc::nn
