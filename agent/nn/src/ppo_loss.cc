#include "svc/nn/ppo_loss.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "svc/nn/softmax.h"

namespace svc::nn {

ClippedSurrogateResult clipped_surrogate(const Matrix& logits,
                                         std::span<const std::uint8_t> actions,
                                         std::span<const Scalar> old_log_probs,
                                         std::span<const Scalar> advantages, double clip,
                                         double entropy_coef) {
  const Eigen::Index n = logits.cols();
  if (static_cast<Eigen::Index>(actions.size()) != n ||
      static_cast<Eigen::Index>(old_log_probs.size()) != n ||
      static_cast<Eigen::Index>(advantages.size()) != n)
    throw std::invalid_argument(
        "clipped_surrogate: one action, old log-probability and advantage per column");
  if (!(clip > 0)) throw std::invalid_argument("clipped_surrogate: clip must be positive");
  const Matrix log_p = log_softmax_columns(logits);
  const Matrix p = log_p.array().exp().matrix();

  ClippedSurrogateResult r;
  r.grad.resize(logits.rows(), n);
  if (n == 0) return r;
  const double inv_n = 1.0 / static_cast<double>(n);
  double loss = 0.0, entropy = 0.0, clipped = 0.0, kl = 0.0;
  for (Eigen::Index j = 0; j < n; ++j) {
    const auto a = static_cast<Eigen::Index>(actions[j]);
    if (a >= logits.rows()) throw std::invalid_argument("clipped_surrogate: action out of range");
    const double adv = advantages[j];
    const double log_ratio = static_cast<double>(log_p(a, j)) - old_log_probs[j];
    const double ratio = std::exp(log_ratio);
    const double bounded = std::clamp(ratio, 1.0 - clip, 1.0 + clip);
    const double h = -(p.col(j).array() * log_p.col(j).array()).sum();
    loss += -std::min(ratio * adv, bounded * adv) - entropy_coef * h;
    entropy += h;
    kl += (ratio - 1.0) - log_ratio;
    if (ratio < 1.0 - clip || ratio > 1.0 + clip) clipped += 1;
    // min() takes the clipped term, a constant, once the ratio has passed the bound on the
    // side the advantage pushes it towards.
    const bool flat = (adv > 0 && ratio > 1.0 + clip) || (adv < 0 && ratio < 1.0 - clip);
    const double surrogate = flat ? 0.0 : adv * ratio;
    for (Eigen::Index i = 0; i < logits.rows(); ++i) {
      const double pi = p(i, j);
      // d(-r A)/dz_i = r A (p_i - [i == a]);  d(-H)/dz_i = p_i (log p_i + H)
      const double g =
          surrogate * (pi - (i == a ? 1.0 : 0.0)) + entropy_coef * pi * (log_p(i, j) + h);
      r.grad(i, j) = static_cast<Scalar>(g * inv_n);
    }
  }
  r.loss = loss * inv_n;
  r.entropy = entropy * inv_n;
  r.clip_fraction = clipped * inv_n;
  r.approx_kl = kl * inv_n;
  return r;
}

LossResult clipped_value_loss(const Matrix& values, std::span<const Scalar> old_values,
                              std::span<const Scalar> returns, double clip) {
  const Eigen::Index n = values.cols();
  if (values.rows() != 1 || static_cast<Eigen::Index>(old_values.size()) != n ||
      static_cast<Eigen::Index>(returns.size()) != n)
    throw std::invalid_argument(
        "clipped_value_loss: one row of values, one old value and one return per column");
  LossResult r;
  r.grad.resize(1, n);
  if (n == 0) return r;
  const double inv_n = 1.0 / static_cast<double>(n);
  double loss = 0.0;
  for (Eigen::Index j = 0; j < n; ++j) {
    const double v = values(0, j), target = returns[j];
    const double plain = (v - target) * (v - target);
    double g = 2.0 * (v - target);
    if (clip > 0) {
      const double old = old_values[j];
      const double v_clipped = old + std::clamp(v - old, -clip, clip);
      const double bounded = (v_clipped - target) * (v_clipped - target);
      // Outside the clip range v_clipped is a constant; when its error is the larger, the
      // sample's loss does not depend on v.
      if (bounded > plain) {
        loss += bounded;
        g = 0.0;
      } else {
        loss += plain;
      }
    } else {
      loss += plain;
    }
    r.grad(0, j) = static_cast<Scalar>(g * inv_n);
  }
  r.loss = loss * inv_n;
  return r;
}

}  // namespace svc::nn
