// The loop that trains any agent on a vector environment, and what it reports. It steps
// all copies with the agent's actions (same-step autoreset, so an ended copy's last
// observation comes beside the next episode's first), hands every step to observe(), and
// keeps the metrics of the last finished episodes for the progress lines.
#pragma once

#include <atomic>
#include <cstdint>
#include <deque>
#include <functional>
#include <stdexcept>
#include <string>

#include "svc/agent/agent.h"
#include "svc/agent/resilient_vector_env.h"

namespace svc::agent {

struct Progress {
  std::uint64_t steps = 0;  // environment steps, all copies together, over all sessions
  double seconds = 0;       // training time over all sessions
  double steps_per_s = 0, updates_per_s = 0;  // in this session
  std::uint64_t episodes = 0, updates = 0;
  // Means over the last (up to) 100 finished episodes.
  double mean_return = 0, mean_dirt_cleaned = 0, mean_efficiency = 0;
  std::uint64_t dropped_episodes = 0, reconnects = 0;  // lost to server failures
};

// The rolling window behind Progress' means.
class EpisodeWindow {
 public:
  explicit EpisodeWindow(std::size_t capacity = 100) : capacity_(capacity) {}
  void add(const Info& info);
  void fill(Progress& progress) const;
  std::uint64_t total() const { return total_; }
  const std::deque<Info>& recent() const { return recent_; }
  // A resumed run's window: its last episodes (oldest first) and how many there were.
  void restore(std::deque<Info> recent, std::uint64_t total);

 private:
  std::size_t capacity_;
  std::deque<Info> recent_;
  std::uint64_t total_ = 0;
};

// How far a run has come, apart from the agent's own state: what a checkpoint keeps so that
// a resumed run (and its learning curve) goes on from there.
struct RunState {
  std::uint64_t steps = 0;
  double seconds = 0;
  EpisodeWindow window;
  std::uint64_t dropped_episodes = 0, reconnects = 0;
};

struct TrainOptions {
  std::uint64_t steps = 100000;  // the run's total, sessions before a resume included
  std::uint64_t seed = 0;        // the first reset's seed (copy i: seed + i)
  double report_every_s = 5.0;
  std::function<void(const Progress&)> report;     // every report_every_s and at the end
  double save_every_s = 0;                         // 0: never
  std::function<void(const RunState&)> save;       // every save_every_s, between two steps
  const std::atomic<bool>* interrupted = nullptr;  // checked between steps
};

// What train() throws when the agent itself failed (act, observe, learn: an allocation in the
// middle of an update, say), with the agent's exception nested. Its state is then unknown -
// some layers stepped, others not - so it must not be saved over a good checkpoint, where an
// error of the environment's leaves the agent between two steps and savable.
class LearnerFailure : public std::runtime_error {
 public:
  LearnerFailure(std::uint64_t step, const std::string& what)
      : std::runtime_error("the learner failed at step " + std::to_string(step) + ": " + what),
        step_(step) {}
  std::uint64_t step() const { return step_; }

 private:
  std::uint64_t step_;
};

// Trains from `state` (a new run: all zero) until state.steps reaches options.steps and
// returns the final progress. `state` is brought up to date after every step, so whatever
// ends the run - an interruption, an exception - leaves in it the state of the last step the
// agent observed. What the agent's own calls throw comes out as a LearnerFailure. A resumed run
// (state.steps > 0) starts new episodes (continuation_seed.h). Stops early, between two steps, when
// *interrupted is set.
Progress train(Agent& agent, ResilientVectorEnv& env, const TrainOptions& options, RunState& state);

}  // namespace svc::agent
