// What an on-policy learner (a2c, ppo) keeps of the steps since its last update - the
// inputs act() saw and what each action led to - and the rollout GAE reads from it.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "svc/agent/agent.h"
#include "svc/agent/features.h"
#include "svc/agent/returns.h"
#include "svc/nn/sequential.h"
#include "svc/nn/sparse.h"

namespace svc::agent {

class OnPolicyRollout {
 public:
  // Appends one step of every copy; the first step after clear() starts a new rollout.
  // `inputs` are act()'s features of t.observations (one column per copy), rewards are
  // multiplied by reward_scale. An action at or beyond `policy_actions` - a STOP forced when
  // walled in, no choice of the policy's - is kept as move 0 without reward and marked
  // forced(), for the learner to give it no advantage. `last`: the step completes the
  // rollout, so every copy not terminated bootstraps from where it led; a truncated one
  // always does. Throws std::invalid_argument when the number of copies changes within a
  // rollout.
  void add(const nn::SparseBatch& inputs, const Transition& t, const FeatureSpec& features,
           int policy_actions, double reward_scale, bool last);
  void clear() { steps_ = 0; }

  int steps() const { return steps_; }
  int copies() const { return copies_; }
  int samples() const { return steps_ * copies_; }
  // Sample k = t * copies + i is step t of copy i.
  const nn::SparseBatch& states() const { return states_; }
  std::span<const std::uint8_t> actions() const { return actions_; }
  std::span<const std::uint8_t> forced() const { return forced_; }

  // The critic's values of the observations the rollout bootstraps from, one per sample (0
  // where it does not), in one inference pass.
  std::vector<nn::Scalar> next_values(nn::Sequential& critic) const;
  // The rollout for estimate_advantages(), with the critic's values of states().
  Rollout view(std::span<const nn::Scalar> values, std::span<const nn::Scalar> next_values) const;

 private:
  int steps_ = 0, copies_ = 0;
  // bootstrap: the next observations whose values GAE needs; bootstrap_samples_: the samples
  // they belong to.
  nn::SparseBatch states_, bootstrap_;
  std::vector<int> bootstrap_samples_;
  std::vector<std::uint8_t> actions_, terminated_, truncated_, forced_;
  std::vector<float> rewards_;
};

}  // namespace svc::agent
