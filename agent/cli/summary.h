// Mean and spread of every episode metric (docs/world.md, Infos and metrics) over evaluated
// episodes.
#pragma once

#include <iosfwd>
#include <string>
#include <vector>

#include "svc/agent/evaluator.h"

namespace svc::agent {

struct MetricSummary {
  std::string name;
  double mean = 0, stddev = 0, min = 0, max = 0;
};

std::vector<MetricSummary> summarize(const std::vector<EpisodeResult>& results);
double mean_metric(const std::vector<EpisodeResult>& results, const std::string& name);
void print_summary(std::ostream& out, const std::string& agent,
                   const std::vector<EpisodeResult>& results);
// With the memory observation: the episodes that reached max_steps, and what their last
// observation's summaries said was left (EpisodeResult::known_dirt_end, frontier_end).
void print_known_left(std::ostream& out, const std::vector<EpisodeResult>& results);
void write_episode_csv(const std::string& path, const std::string& agent,
                       const std::vector<EpisodeResult>& results);

}  // namespace svc::agent
