#include "svc/agent/compass_agent.h"

#include <stdexcept>

#include "learner_inputs.h"
#include "svc/agent/observation_queries.h"

namespace svc::agent {
namespace {

FeatureSpec compass_features(const v1::EnvSpec& spec) {
  if (spec.config().observation() != v1::OBSERVATION_MODE_MEMORY ||
      spec.config().memory_compass() != 1)
    throw std::invalid_argument(
        "compass: needs the memory observation with its compass (--set observation=memory "
        "--set memory_compass=1)");
  Parameters none;  // the encoding's own parameters (bumper, ...) are not the compass's
  return feature_spec(spec, none, 1);
}

}  // namespace

CompassAgent::CompassAgent(AgentOptions& options)
    : rng_(options.seed),
      features_(compass_features(options.spec)),
      tie_break_(options.parameters.integer("tie_break", 0)) {
  if (tie_break_ < 0 || tie_break_ > 2)
    throw std::invalid_argument("compass: tie_break is 0 (random), 1 (first) or 2 (keep going)");
}

void CompassAgent::act(const Observations& observations, std::span<std::uint8_t> actions) {
  for (int i = 0; i < observations.count; ++i) {
    const std::uint8_t favoured = compass_actions(observations[i], features_);
    std::uint8_t moves[4];
    std::uint32_t n = 0;
    for (int a = 0; a < 4; ++a)
      if (favoured >> a & 1) moves[n++] = static_cast<std::uint8_t>(a);
    if (last_.size() < static_cast<std::size_t>(observations.count))
      last_.resize(static_cast<std::size_t>(observations.count), kStopAction);
    std::uint8_t& last = last_[static_cast<std::size_t>(i)];
    if (n == 0)
      actions[i] = kStopAction;
    else if (n == 1 || tie_break_ == 1)
      actions[i] = moves[0];
    else if (tie_break_ == 2)
      actions[i] = last < 4 && (favoured >> last & 1) ? last : moves[0];
    else
      actions[i] = moves[rng_.below(n)];
    last = actions[i];
  }
}

}  // namespace svc::agent
