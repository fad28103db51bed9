#include "svc/agent/action_shaping.h"

#include "svc/agent/action_mask.h"
#include "svc/agent/observation_queries.h"

namespace svc::agent {

void ActionShaping::act(const Observations& observations, const FeatureSpec& features,
                        nn::Matrix& logits) {
  const auto copies = static_cast<std::size_t>(observations.count);
  acting_blocked_.resize(copies);
  acting_favoured_.assign(copies, 0);
  for (int i = 0; i < observations.count; ++i) {
    const auto k = static_cast<std::size_t>(i);
    acting_blocked_[k] = blocked_moves(observations[i], features);
    if (mask_walls_) mask_moves(logits, i, acting_blocked_[k]);
    if (prior_ > 0) {
      acting_favoured_[k] = favoured(observations[i], features);
      favour_actions(logits, i, acting_favoured_[k], prior_);
    }
  }
}

void ActionShaping::keep(bool rollout_start) {
  if (rollout_start) forget();
  if (mask_walls_)
    blocked_.insert(blocked_.end(), acting_blocked_.begin(), acting_blocked_.end());
  else
    blocked_.resize(blocked_.size() + acting_blocked_.size(), 0);
  favoured_.insert(favoured_.end(), acting_favoured_.begin(), acting_favoured_.end());
}

void ActionShaping::keep(std::span<const std::uint8_t> observation, const FeatureSpec& features) {
  blocked_.push_back(mask_walls_ ? blocked_moves(observation, features) : 0);
  favoured_.push_back(prior_ > 0 ? favoured(observation, features) : 0);
}

std::uint8_t ActionShaping::favoured(std::span<const std::uint8_t> observation,
                                     const FeatureSpec& features) const {
  const std::uint8_t all = compass_actions(observation, features);
  return first_only_ ? static_cast<std::uint8_t>(all & -all) : all;
}

void ActionShaping::forget() {
  blocked_.clear();
  favoured_.clear();
}

void ActionShaping::swap_samples(ActionShaping& other) {
  blocked_.swap(other.blocked_);
  favoured_.swap(other.favoured_);
}

void ActionShaping::apply(nn::Matrix& logits, Eigen::Index column, std::size_t sample) const {
  mask_moves(logits, column, blocked_[sample]);
  favour_actions(logits, column, favoured_[sample], prior_);
}

}  // namespace svc::agent
