// The targets the policy-gradient learners train on, as pure functions so that tests can
// check them against hand-computed numbers.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "svc/nn/scalar.h"

namespace svc::agent {

// A rollout of `steps` steps of `copies` copies; sample k = t * copies + i is step t of copy i.
struct Rollout {
  int steps = 0, copies = 0;
  std::span<const float> rewards;  // as learned from (already scaled)
  std::span<const std::uint8_t> terminated, truncated;
  std::span<const nn::Scalar> values;  // v(s_t), the critic's, per sample
  // v of where each step led, read only where the rollout needs it: where the episode was
  // truncated (the value of its final observation) and at the rollout's last step.
  std::span<const nn::Scalar> next_values;
};

struct Advantages {
  std::vector<nn::Scalar> advantages;  // A_t per sample
  std::vector<nn::Scalar> returns;     // A_t + v(s_t): the critic's targets
};

// Generalised advantage estimation (Schulman et al. 2016) over the rollout:
//   delta_t = r_t + gamma * v_next(t) - v(s_t),  A_t = delta_t + gamma * lambda * A_{t+1},
// where v_next(t) is 0 at a termination, v(final observation) at a truncation, v(s_{t+1})
// inside the rollout and next_values at its last step; nothing flows across an episode's end.
// lambda = 1 gives the n-step returns of A2C (Mnih et al. 2016) bootstrapped at the rollout's
// end.
Advantages estimate_advantages(const Rollout& rollout, double gamma, double lambda);

// Discounted returns G_t = r_t + gamma * G_{t+1} of one episode's rewards, the last one
// completed with `bootstrap` (0 after a termination, v(s_T) after a truncation).
std::vector<nn::Scalar> discounted_returns(std::span<const float> rewards, double gamma,
                                           double bootstrap);

}  // namespace svc::agent
