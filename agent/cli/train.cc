#include <chrono>
#include <cstdio>
#include <memory>
#include <optional>
#include <ostream>
#include <stdexcept>

#include "run.h"
#include "run_setup.h"
#include "training_checkpoint.h"
#include "training_log.h"

namespace svc::agent {
namespace {

std::string progress_line(const std::string& algo, const Progress& p) {
  char line[320];
  std::snprintf(line, sizeof line,
                "[%s] steps %llu  %.0f steps/s  updates %llu (%.1f/s)  episodes %llu  "
                "return %.2f  dirt_cleaned %.3f  efficiency %.3f",
                algo.c_str(), static_cast<unsigned long long>(p.steps), p.steps_per_s,
                static_cast<unsigned long long>(p.updates), p.updates_per_s,
                static_cast<unsigned long long>(p.episodes), p.mean_return, p.mean_dirt_cleaned,
                p.mean_efficiency);
  std::string s = line;
  if (p.dropped_episodes > 0)
    s += "  dropped " + std::to_string(p.dropped_episodes) + " (" + std::to_string(p.reconnects) +
         " reconnects)";
  return s + "\n";
}

}  // namespace

Progress run_train(const RunOptions& options, std::ostream& out,
                   const std::atomic<bool>* interrupted) {
  RunOptions o = options;
  if (!o.resume.empty() && !o.load.empty())
    throw std::invalid_argument(
        "--resume and --load exclude each other (--resume continues a run, --load starts a new "
        "one from a checkpoint's weights)");
  if (o.save_every_s < 0 || o.server_wait_s < 0)
    throw std::invalid_argument("--save-every and --server-wait must not be negative");
  if (o.save_every_s > 0 && o.save.empty() && o.resume.empty())
    throw std::invalid_argument("--save-every needs --save (or --resume)");
  if (!(o.report_every_s > 0)) throw std::invalid_argument("--progress-every must be positive");
  const auto reader = read_checkpoint(o.resume.empty() ? o.load : o.resume);
  RunState state;
  if (!o.resume.empty()) {
    state = run_state_of(*reader);
    if (o.save.empty()) o.save = o.resume;
  }
  check_writable(o.save, "--save");
  check_writable(o.log, "--log");

  Recovery recovery;
  recovery.wait = std::chrono::milliseconds(static_cast<std::int64_t>(o.server_wait_s * 1000));
  recovery.interrupted = interrupted;
  recovery.log = [&out, algo = o.algo](const std::string& line) {
    out << "[" << algo << "] " << line << "\n" << std::flush;
  };
  ResilientVectorEnv env(o.connect, client_options(o), o.config, o.envs, o.seed, recovery);
  const v1::EnvSpec& spec = env.spec();
  Parameters used;
  auto agent = make_agent(o, spec, env.num_copies(), reader.get(), &used);
  if (!o.resume.empty())
    out << "[" << o.algo << "] resuming " << o.resume << " at step " << state.steps << " (episodes "
        << state.window.total() << ", updates " << agent->updates() << ")\n";

  std::unique_ptr<TrainingLog> log;
  if (!o.log.empty())
    log = std::make_unique<TrainingLog>(
        o.log, o.resume.empty() ? std::nullopt : std::optional<std::uint64_t>(state.steps));
  auto save = [&](const RunState& s) { save_training_checkpoint(o, *agent, spec, used, &s); };

  TrainOptions t;
  t.steps = o.steps;
  t.seed = o.seed;
  t.report_every_s = o.report_every_s;
  t.interrupted = interrupted;
  t.report = [&](const Progress& p) {
    out << progress_line(o.algo, p) << std::flush;
    if (log) log->write(p);
  };
  if (!o.save.empty() && o.save_every_s > 0) {
    t.save_every_s = o.save_every_s;
    t.save = save;
  }
  // A run stopped before its first step has learned nothing: it must not replace the file
  // --save names (another run's checkpoint, or the one it resumes) with its untrained agent.
  const std::uint64_t first_step = state.steps;
  auto learned = [&] { return state.steps > first_step; };
  Progress p;
  try {
    p = train(*agent, env, t, state);
  } catch (const LearnerFailure& failure) {
    if (!o.save.empty())
      out << "[" << o.algo << "] " << failure.what() << ": not saved, its state may be half "
          << "updated (" << o.save << " left as it was)\n";
    throw;
  } catch (...) {
    // Whatever else went wrong (the server, the network, a file), the agent is between two
    // steps: what it learned up to the last one is kept.
    if (!o.save.empty() && learned()) {
      try {
        save(state);
        out << "[" << o.algo << "] error at step " << state.steps << ": saved " << o.save << "\n";
      } catch (const std::exception& not_saved) {
        out << "[" << o.algo << "] error at step " << state.steps
            << ", and not saved: " << not_saved.what() << "\n";
      }
    } else if (!o.save.empty()) {
      out << "[" << o.algo << "] error before the run's first step: " << o.save
          << " left as it was\n";
    }
    throw;
  }
  const bool stopped = interrupted && interrupted->load();
  if (!o.save.empty() && stopped && !learned()) {
    out << "interrupted before the run's first step: " << o.save << " left as it was\n";
    return p;
  }
  if (stopped) out << "interrupted: saving the checkpoint\n";
  if (!o.save.empty()) {
    save(state);
    out << "saved " << o.save << "\n";
  }
  return p;
}

}  // namespace svc::agent
