#include "svc/agent/compass_agent.h"

#include <stdexcept>

#include "svc/agent/features.h"

namespace svc::agent {

CompassAgent::CompassAgent(AgentOptions& options) : rng_(options.seed) {
  const auto& shape = options.spec.observation_shape();
  if (options.spec.config().observation() != v1::OBSERVATION_MODE_MEMORY ||
      options.spec.config().memory_compass() != 1 || shape.size() != 3 || shape[0] < 10)
    throw std::invalid_argument(
        "compass: needs the memory observation with its compass (--set observation=memory "
        "--set memory_compass=1)");
  plane_ = static_cast<std::size_t>(shape[1]) * shape[2];
  compass_offset_ = static_cast<std::size_t>(shape[0] - 10) * plane_;  // the last ten planes
}

void CompassAgent::act(const Observations& observations, std::span<std::uint8_t> actions) {
  for (int i = 0; i < observations.count; ++i) {
    const std::uint8_t* compass = observations[i].data() + compass_offset_;
    actions[i] = kStopAction;
    for (int target = 0; target < 2; ++target) {  // dirt, then frontier
      std::uint8_t moves[4];
      std::uint32_t n = 0;
      for (int a = 0; a < 4; ++a)
        if (compass[static_cast<std::size_t>(5 * target + a) * plane_])
          moves[n++] = static_cast<std::uint8_t>(a);
      if (n) {
        actions[i] = moves[n == 1 ? 0 : rng_.below(n)];
        break;
      }
    }
  }
}

}  // namespace svc::agent
