#include "svc/agent/bumper_input.h"

#include <algorithm>

#include "svc/agent/observation_queries.h"

namespace svc::agent {

std::span<const int> BumperInput::sense(const Observations& observations,
                                        const FeatureSpec& features) {
  const auto copies = static_cast<std::size_t>(observations.count);
  last_action_.resize(copies, -1);
  bumped_.assign(copies, -1);
  if (!features.bumper) return bumped_;
  // One-hot frames show a bump in themselves; the memory observation has one frame, so
  // the one before is kept here.
  const bool memory = features.encoding == Encoding::kMemory;
  previous_.resize(observations.data.size());
  for (std::size_t i = 0; i < copies; ++i) {
    const auto now = observations[static_cast<int>(i)];
    const std::span<std::uint8_t> before(previous_.data() + i * observations.size,
                                         observations.size);
    bumped_[i] = bumped_move(now, before, features, last_action_[i]);
    if (memory) std::copy(now.begin(), now.end(), before.begin());
  }
  return bumped_;
}

void BumperInput::episodes_ended(const Transition& t) {
  if (last_action_.size() != static_cast<std::size_t>(t.observations.count)) return;
  for (int i = 0; i < t.observations.count; ++i)
    if (t.terminated[i] || t.truncated[i]) last_action_[static_cast<std::size_t>(i)] = -1;
}

}  // namespace svc::agent
