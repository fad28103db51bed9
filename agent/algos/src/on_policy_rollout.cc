#include "svc/agent/on_policy_rollout.h"

#include <stdexcept>

#include "svc/agent/observation_queries.h"

namespace svc::agent {

void OnPolicyRollout::add(const nn::SparseBatch& inputs, const Transition& t,
                          const FeatureSpec& features, int policy_actions, double reward_scale,
                          bool last) {
  const int copies = t.observations.count;
  if (inputs.cols() != copies)
    throw std::logic_error("rollout: a step whose inputs are not those of its observations");
  if (steps_ == 0) {
    copies_ = copies;
    states_.clear(features.inputs());
    bootstrap_.clear(features.inputs());
    bootstrap_samples_.clear();
    actions_.clear();
    forced_.clear();
    terminated_.clear();
    truncated_.clear();
    rewards_.clear();
  } else if (copies != copies_) {
    throw std::invalid_argument("rollout: the number of copies changed within a rollout");
  }
  states_.append(inputs);
  for (int i = 0; i < copies; ++i) {
    if (!t.terminated[i] && (t.truncated[i] || last)) {
      append_sparse_features(
          t.next_observations[i], features, bootstrap_,
          bumped_move(t.next_observations[i], t.observations[i], features, t.actions[i]));
      bootstrap_samples_.push_back(steps_ * copies + i);
    }
    const bool forced = t.actions[i] >= policy_actions;
    rewards_.push_back(forced ? 0.0f : static_cast<float>(reward_scale * t.rewards[i]));
    actions_.push_back(forced ? 0 : t.actions[i]);
    forced_.push_back(forced);
  }
  terminated_.insert(terminated_.end(), t.terminated.begin(), t.terminated.end());
  truncated_.insert(truncated_.end(), t.truncated.begin(), t.truncated.end());
  ++steps_;
}

std::vector<nn::Scalar> OnPolicyRollout::next_values(nn::Sequential& critic) const {
  std::vector<nn::Scalar> next(static_cast<std::size_t>(samples()), 0);
  if (bootstrap_.cols() == 0) return next;
  const nn::Matrix v = critic.forward(bootstrap_, nn::Mode::kInference);
  for (int j = 0; j < bootstrap_.cols(); ++j)
    next[static_cast<std::size_t>(bootstrap_samples_[static_cast<std::size_t>(j)])] = v(0, j);
  return next;
}

Rollout OnPolicyRollout::view(std::span<const nn::Scalar> values,
                              std::span<const nn::Scalar> next_values) const {
  if (values.size() != static_cast<std::size_t>(samples()) || next_values.size() != values.size())
    throw std::invalid_argument("rollout: one value and one next value per sample");
  return Rollout{steps_, copies_, rewards_, terminated_, truncated_, values, next_values};
}

}  // namespace svc::agent
