// Evaluation: `episodes` episodes, episode k on the map of seed + k (so two agents evaluated
// with the same seed face the same maps), the agent frozen. Copies run episodes in rounds:
// copy i of a round starting at episode k resets with seed k + i, and only its first
// episode counts.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "svc/agent/agent.h"
#include "svc/client/remote_vector_env.h"

namespace svc::agent {

struct EpisodeResult {
  std::uint64_t seed = 0;
  Info info;               // the metrics at the episode's end (docs/world.md, Infos and metrics)
  bool truncated = false;  // it ran out of steps (max_steps), no STOP or wall ended it
  // With the memory observation, its two summaries in the episode's last observation:
  // reachable known dirt and frontier (each at most 255), what the robot knew was left when
  // the episode ended; -1 with other observations.
  int known_dirt_end = -1;
  int frontier_end = -1;
};

std::vector<EpisodeResult> evaluate(Agent& agent, RemoteVectorEnv& env, int episodes,
                                    std::uint64_t seed);

// The episode metrics by name (docs/world.md, Infos and metrics): svc::metric_names() and
// svc::metric() (the client's, derived from svc.proto).
using svc::metric;
using svc::metric_names;

}  // namespace svc::agent
