// What an on-policy learner does to its policy's logits beyond the network, kept per sample
// of its rollout so that the update sees the policy that acted: the moves into walls it
// masked (mask_walls, action_mask.h) and the actions a compass prior favoured.
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include "svc/agent/agent.h"
#include "svc/agent/features.h"
#include "svc/nn/scalar.h"

namespace svc::agent {

class ActionShaping {
 public:
  // `prior` > 0 favours compass_actions() by that much (the memory observation's compass);
  // `first_only`: only the first of several equally good compass actions in action order
  // (what the compass agent's tie_break=1 plays) instead of all of them.
  ActionShaping(bool mask_walls, double prior, bool first_only = false)
      : mask_walls_(mask_walls), prior_(prior), first_only_(first_only) {}

  // act(): the blocked moves of every copy (kept even without the mask, for walled()) and,
  // with a prior, the favoured actions; shapes column i of `logits` for copy i.
  void act(const Observations& observations, const FeatureSpec& features, nn::Matrix& logits);
  double prior() const { return prior_; }
  // Copy i's four neighbours are all walls (walled_in()), as act() saw them.
  bool walled(int copy) const { return acting_blocked_[static_cast<std::size_t>(copy)] == 0xF; }

  // observe(): act()'s copies become the rollout's next samples; `rollout_start` first forgets
  // the previous rollout's.
  void keep(bool rollout_start);
  // For a learner whose update draws its samples from a pool instead (reinforce): the shaping
  // of `observation` becomes the next sample, after forget() started a new batch.
  void keep(std::span<const std::uint8_t> observation, const FeatureSpec& features);
  void forget();
  // Exchanges the rollout's samples with `other`'s (a lagged update's, which must shape as
  // this one does), leaving what act() saw last here.
  void swap_samples(ActionShaping& other);
  // The update: shapes column `column` of `logits` as act() shaped sample `sample`.
  void apply(nn::Matrix& logits, Eigen::Index column, std::size_t sample) const;

 private:
  // compass_actions(), or its first action with first_only.
  std::uint8_t favoured(std::span<const std::uint8_t> observation,
                        const FeatureSpec& features) const;

  bool mask_walls_;
  double prior_;
  bool first_only_ = false;
  // Per copy of the last act(), and per sample of the rollout (0: nothing masked or favoured).
  std::vector<std::uint8_t> acting_blocked_, acting_favoured_, blocked_, favoured_;
};

}  // namespace svc::agent
