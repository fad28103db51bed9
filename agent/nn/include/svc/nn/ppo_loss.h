// The losses of proximal policy optimisation (Schulman et al. 2017) on one minibatch, one
// column per sample, as pure functions so that tests can check them against hand-computed
// numbers and finite differences.
#pragma once

#include <cstdint>
#include <span>

#include "svc/nn/mse.h"

namespace svc::nn {

struct ClippedSurrogateResult {
  double loss = 0.0;
  double entropy = 0.0;        // mean entropy of the distributions
  double clip_fraction = 0.0;  // share of samples whose ratio lies outside [1 - clip, 1 + clip]
  double approx_kl = 0.0;      // mean of (r - 1) - log r, the estimate of KL(old || new)
  Matrix grad;                 // d loss / d logits
};

// The clipped surrogate objective on logits, as a loss to minimise:
//   r_i = pi(a_i | s_i) / pi_old(a_i | s_i) = exp(log pi(a_i | s_i) - old_log_probs_i)
//   L = -mean_i min(r_i A_i, clip(r_i, 1 - clip, 1 + clip) A_i) - entropy_coef * mean_i H_i
// A sample whose ratio has left the clip range in the direction its advantage favours
// contributes a constant: its surrogate gradient is 0, so one rollout cannot push the policy
// far from the one that collected it. clip must be positive.
ClippedSurrogateResult clipped_surrogate(const Matrix& logits,
                                         std::span<const std::uint8_t> actions,
                                         std::span<const Scalar> old_log_probs,
                                         std::span<const Scalar> advantages, double clip,
                                         double entropy_coef);

// The value loss mean_i (v_i - R_i)^2 on the critic's outputs `values` (1 x n); with clip > 0
// PPO's clipped form mean_i max((v_i - R_i)^2, (v_clipped_i - R_i)^2), where
// v_clipped = old_values + clamp(v - old_values, -clip, clip): the critic, too, stays near
// the one the advantages came from. clip <= 0 is the plain squared error (Stable-Baselines3's
// default).
LossResult clipped_value_loss(const Matrix& values, std::span<const Scalar> old_values,
                              std::span<const Scalar> returns, double clip);

}  // namespace svc::nn
