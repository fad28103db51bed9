#include "svc/agent/random_agent.h"

namespace svc::agent {

RandomAgent::RandomAgent(AgentOptions& options)
    : rng_(options.seed), choices_(options.parameters.integer("with_stop", 0) ? 5u : 4u) {}

void RandomAgent::act(const Observations& observations, std::span<std::uint8_t> actions) {
  for (int i = 0; i < observations.count; ++i)
    actions[i] = static_cast<std::uint8_t>(rng_.below(choices_));
}

}  // namespace svc::agent
