#include "svc/agent/trainer.h"

#include <chrono>
#include <exception>
#include <vector>

#include "svc/agent/continuation_seed.h"

namespace svc::agent {

void EpisodeWindow::add(const Info& info) {
  recent_.push_back(info);
  if (recent_.size() > capacity_) recent_.pop_front();
  ++total_;
}

void EpisodeWindow::restore(std::deque<Info> recent, std::uint64_t total) {
  while (recent.size() > capacity_) recent.pop_front();
  recent_ = std::move(recent);
  total_ = total;
}

void EpisodeWindow::fill(Progress& p) const {
  p.episodes = total_;
  if (recent_.empty()) return;
  double r = 0, d = 0, e = 0;
  for (const auto& i : recent_) {
    r += i.episode_return;
    d += i.dirt_cleaned;
    e += i.efficiency;
  }
  const auto n = static_cast<double>(recent_.size());
  p.mean_return = r / n;
  p.mean_dirt_cleaned = d / n;
  p.mean_efficiency = e / n;
}

namespace {

template <class Call>
void in_learner(std::uint64_t step, Call&& call) {
  try {
    call();
  } catch (const std::exception& e) {
    std::throw_with_nested(LearnerFailure(step, e.what()));
  }
}

}  // namespace

Progress train(Agent& agent, ResilientVectorEnv& env, const TrainOptions& options,
               RunState& state) {
  using Clock = std::chrono::steady_clock;
  const auto start = Clock::now();
  auto last_report = start, last_save = start;
  const int copies = env.num_copies();
  const std::size_t size = env.observation_size();
  const RunState before = state;
  const std::uint64_t updates_before = agent.updates();

  agent.set_training(true);
  const std::uint64_t seed =
      state.steps == 0 ? options.seed : continuation_seed(options.seed, state.steps);
  std::vector<std::uint8_t> current(env.reset(seed).observations);
  std::vector<std::uint8_t> next(current.size()), actions(copies);
  Progress progress;
  std::uint64_t reported_at = ~std::uint64_t{0};

  auto fill = [&](Clock::time_point now) {
    const double session = std::chrono::duration<double>(now - start).count();
    progress.steps = state.steps;
    progress.seconds = state.seconds;
    progress.updates = agent.updates();
    progress.steps_per_s = session > 0 ? (state.steps - before.steps) / session : 0;
    progress.updates_per_s = session > 0 ? (progress.updates - updates_before) / session : 0;
    progress.dropped_episodes = state.dropped_episodes;
    progress.reconnects = state.reconnects;
    state.window.fill(progress);
  };
  auto due = [](Clock::time_point now, Clock::time_point last, double every) {
    return std::chrono::duration<double>(now - last).count() >= every;
  };

  while (state.steps < options.steps) {
    if (options.interrupted && options.interrupted->load()) break;
    const Observations obs{current, copies, size};
    // Every step, from the run's own count: a schedule (lr_decay) moves smoothly and a resumed
    // run goes on where it was, not from the last progress line's count.
    in_learner(state.steps, [&] {
      agent.set_training_progress(static_cast<double>(state.steps) /
                                  static_cast<double>(options.steps));
      agent.act(obs, actions);
    });
    env.send_step(actions);
    in_learner(state.steps, [&] { agent.learn(); });  // while the server steps
    const Batch& b = env.receive_step();
    where_actions_led(b, size, next);
    // The episodes a lost server took with it did not finish: they are counted apart.
    if (!env.dropped())
      for (const Info& ended : b.final_infos) state.window.add(ended);
    in_learner(state.steps, [&] {
      agent.observe(Transition{obs, actions, b.rewards, b.terminated, b.truncated,
                               Observations{next, copies, size}});
    });
    current = b.observations;

    const auto now = Clock::now();
    state.steps += static_cast<std::uint64_t>(copies);
    state.seconds = before.seconds + std::chrono::duration<double>(now - start).count();
    state.dropped_episodes = before.dropped_episodes + env.dropped_episodes();
    state.reconnects = before.reconnects + env.reconnects();
    if (options.report && due(now, last_report, options.report_every_s)) {
      fill(now);
      options.report(progress);
      last_report = now;
      reported_at = state.steps;
    }
    if (options.save && options.save_every_s > 0 && due(now, last_save, options.save_every_s)) {
      // No learn() first: an update the next act() would not otherwise have seen yet (or a
      // reinforce mini-batch more) would make the run depend on when the saves fall. A
      // rollout complete but not learned from yet is left out, as one in progress is.
      options.save(state);
      last_save = Clock::now();
    }
  }
  in_learner(state.steps, [&] {
    agent.learn();  // what the last step completed
    agent.finish_learning();
  });
  fill(Clock::now());
  // The final line, unless the last step's line was just printed.
  if (options.report && reported_at != state.steps) options.report(progress);
  return progress;
}

}  // namespace svc::agent
