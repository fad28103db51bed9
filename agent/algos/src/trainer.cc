#include "svc/agent/trainer.h"

#include <chrono>
#include <stdexcept>
#include <vector>

namespace svc::agent {

void EpisodeWindow::add(const Info& info) {
  recent_.push_back(info);
  if (recent_.size() > capacity_) recent_.pop_front();
  ++total_;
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

Progress train(Agent& agent, RemoteVectorEnv& env, const TrainOptions& options) {
  if (env.spec().autoreset() != v1::AUTORESET_MODE_SAME_STEP)
    throw std::invalid_argument("train: the vector environment must use same-step autoreset");
  using Clock = std::chrono::steady_clock;
  const auto start = Clock::now();
  auto last_report = start;
  const int copies = env.num_copies();
  const std::size_t size = env.observation_size();

  agent.set_training(true);
  std::vector<std::uint8_t> current(env.reset(options.seed).observations);
  std::vector<std::uint8_t> next(current.size()), actions(copies);
  EpisodeWindow window;
  Progress progress;
  const std::uint64_t updates_at_start = agent.updates();

  auto fill = [&](Clock::time_point now) {
    progress.seconds = std::chrono::duration<double>(now - start).count();
    progress.updates = agent.updates();
    progress.steps_per_s = progress.seconds > 0 ? progress.steps / progress.seconds : 0;
    progress.updates_per_s =
        progress.seconds > 0 ? (progress.updates - updates_at_start) / progress.seconds : 0;
    window.fill(progress);
  };

  while (progress.steps < options.steps) {
    if (options.interrupted && options.interrupted->load()) break;
    const Observations obs{current, copies, size};
    agent.set_training_progress(static_cast<double>(progress.steps) /
                                static_cast<double>(options.steps));
    agent.act(obs, actions);
    env.send_step(actions);
    agent.learn();  // while the server steps
    const Batch& b = env.receive_step();
    where_actions_led(b, size, next);
    for (const Info& ended : b.final_infos) window.add(ended);
    agent.observe(Transition{obs, actions, b.rewards, b.terminated, b.truncated,
                             Observations{next, copies, size}});
    current = b.observations;
    progress.steps += static_cast<std::uint64_t>(copies);

    const auto now = Clock::now();
    if (options.report &&
        std::chrono::duration<double>(now - last_report).count() >= options.report_every_s) {
      fill(now);
      options.report(progress);
      last_report = now;
    }
  }
  agent.learn();  // what the last step completed
  fill(Clock::now());
  if (options.report) options.report(progress);
  return progress;
}

}  // namespace svc::agent
