#include "greedy_agent.h"

namespace svc::agent {

GreedyAgent::GreedyAgent(AgentOptions& o) {
  const auto& c = o.spec.config();
  planner_options_.view_radius = c.has_view_radius() ? static_cast<int>(c.view_radius()) : 5;
  planner_options_.encoding = c.observation() == v1::OBSERVATION_MODE_CELLS
                                  ? planner::ObservationEncoding::kCells
                                  : planner::ObservationEncoding::kGray;
  planner_options_.prefer_isolated_dirt = o.parameters.integer("prefer_isolated_dirt", 1) != 0;
  if (c.observation() == v1::OBSERVATION_MODE_RGB || c.observation() == v1::OBSERVATION_MODE_MEMORY)
    throw std::invalid_argument(
        "greedy: needs the gray or cells observation (it keeps its own map)");
  planners_.assign(static_cast<std::size_t>(o.num_copies),
                   planner::GreedyPlanner(planner_options_));
}

void GreedyAgent::act(const Observations& observations, std::span<std::uint8_t> actions) {
  if (static_cast<int>(planners_.size()) < observations.count)
    planners_.resize(static_cast<std::size_t>(observations.count),
                     planner::GreedyPlanner(planner_options_));
  for (int i = 0; i < observations.count; ++i)
    actions[i] = static_cast<std::uint8_t>(planners_[i].act(observations[i]));
}

void GreedyAgent::observe(const Transition& t) {
  for (int i = 0; i < t.observations.count; ++i)
    if (t.terminated[i] || t.truncated[i]) planners_[i].reset();
}

}  // namespace svc::agent
