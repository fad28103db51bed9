// The greedy planner (agent/planner) as an Agent: one planner per copy, forgetting its map
// when the copy's episode ends.
#pragma once

#include <vector>

#include "svc/agent/agent.h"
#include "svc/agent/registry.h"
#include "svc/planner/greedy_planner.h"

namespace svc::agent {

class GreedyAgent : public Agent {
 public:
  explicit GreedyAgent(AgentOptions& options);
  std::string_view algorithm() const override { return "greedy"; }
  void act(const Observations& observations, std::span<std::uint8_t> actions) override;
  void observe(const Transition& transition) override;

 private:
  planner::GreedyPlannerOptions planner_options_;
  std::vector<planner::GreedyPlanner> planners_;
};

}  // namespace svc::agent
