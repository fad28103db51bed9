// The bumper input of each copy (observation_queries.h, bumped_move) as a learner that acts on it
// tracks it from step to step: the move it chose last, forgotten when the copy's episode
// ends, and in memory mode the observation it acted on last.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "svc/agent/agent.h"
#include "svc/agent/features.h"

namespace svc::agent {

class BumperInput {
 public:
  // Each copy's bumped_move() of `observations` (-1 for none, and for all without
  // features.bumper), for act()'s features; then remembers the observations.
  std::span<const int> sense(const Observations& observations, const FeatureSpec& features);
  // act() chose `action` for `copy`.
  void chose(int copy, int action) { last_action_[static_cast<std::size_t>(copy)] = action; }
  // A copy whose episode ended starts the next one with no move tried.
  void episodes_ended(const Transition& t);

 private:
  std::vector<int> last_action_, bumped_;
  std::vector<std::uint8_t> previous_;
};

}  // namespace svc::agent
