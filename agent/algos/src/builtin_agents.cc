#include "greedy_agent.h"
#include "svc/agent/a2c.h"
#include "svc/agent/compass_agent.h"
#include "svc/agent/ppo.h"
#include "svc/agent/random_agent.h"
#include "svc/agent/registry.h"
#include "svc/agent/reinforce.h"
#include "svc/agent/svc_a2c.h"

namespace svc::agent {

void register_builtin_agents(Registry& r) {
  r.add("random", "uniform over the four moves (--param with_stop=1 adds STOP)",
        [](AgentOptions& o) { return std::make_unique<RandomAgent>(o); });
  r.add("reinforce", "REINFORCE with a learned value baseline (Sutton & Barto 13.4)",
        [](AgentOptions& o) { return std::make_unique<Reinforce>(o); });
  r.add("svc-a2c", "the paper's actor-critic: replay memory, critic-gradient actor, soft targets",
        [](AgentOptions& o) { return std::make_unique<SvcA2c>(o); });
  r.add("a2c", "synchronous advantage actor-critic (Mnih et al. 2016, SB3 defaults)",
        [](AgentOptions& o) { return std::make_unique<A2c>(o); });
  r.add("ppo", "proximal policy optimisation, clipped objective (Schulman et al. 2017)",
        [](AgentOptions& o) { return std::make_unique<Ppo>(o); });
  r.add("compass", "follows the memory observation's compass: nearest known dirt, then frontier",
        [](AgentOptions& o) { return std::make_unique<CompassAgent>(o); });
  r.add("greedy", "BFS to the nearest seen dirt, then the nearest frontier (agent/planner)",
        [](AgentOptions& o) { return std::make_unique<GreedyAgent>(o); });
}

Registry& default_registry() {
  static Registry* r = [] {
    auto* reg = new Registry;
    register_builtin_agents(*reg);
    return reg;
  }();
  return *r;
}

}  // namespace svc::agent
