// The loop that trains any agent on a vector environment, and what it reports. It steps
// all copies with the agent's actions (same-step autoreset, so an ended copy's last
// observation comes beside the next episode's first), hands every step to observe(), and
// keeps the metrics of the last finished episodes for the progress lines.
#pragma once

#include <atomic>
#include <cstdint>
#include <deque>
#include <functional>

#include "svc/agent/agent.h"
#include "svc/client/vector_env.h"

namespace svc::agent {

struct Progress {
  std::uint64_t steps = 0;  // environment steps, all copies together
  double seconds = 0, steps_per_s = 0, updates_per_s = 0;
  std::uint64_t episodes = 0, updates = 0;
  // Means over the last (up to) 100 finished episodes.
  double mean_return = 0, mean_dirt_cleaned = 0, mean_efficiency = 0;
};

// The rolling window behind Progress' means.
class EpisodeWindow {
 public:
  explicit EpisodeWindow(std::size_t capacity = 100) : capacity_(capacity) {}
  void add(const Info& info);
  void fill(Progress& progress) const;
  std::uint64_t total() const { return total_; }

 private:
  std::size_t capacity_;
  std::deque<Info> recent_;
  std::uint64_t total_ = 0;
};

struct TrainOptions {
  std::uint64_t steps = 100000;
  std::uint64_t seed = 0;  // the first reset's seed (copy i: seed + i)
  double report_every_s = 5.0;
  std::function<void(const Progress&)> report;     // every report_every_s and at the end
  const std::atomic<bool>* interrupted = nullptr;  // checked between steps
};

// Returns the final progress. Stops early, between two steps, when *interrupted is set.
Progress train(Agent& agent, RemoteVectorEnv& env, const TrainOptions& options);

}  // namespace svc::agent
