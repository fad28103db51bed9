#include "run.h"

#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <optional>
#include <ostream>
#include <stdexcept>

#include "summary.h"
#include "svc/client/client.h"
#include "svc/client/vector_env.h"
#include "svc/nn/checkpoint.h"
#include "svc/record/episode_recorder.h"
#include "training_checkpoint.h"
#include "training_log.h"

namespace svc::agent {
namespace {

ClientOptions client_options(const RunOptions& o, const std::string& role = "") {
  if (!(o.deadline_s > 0)) throw std::invalid_argument("--deadline must be positive");
  ClientOptions co;
  co.client_name = "svc-agent " + o.algo + role;
  co.deadline = std::chrono::milliseconds(static_cast<std::int64_t>(o.deadline_s * 1000));
  return co;
}

// The clients and the vector handle spread over them (evaluation).
struct Connection {
  std::vector<std::unique_ptr<Client>> clients;
  std::unique_ptr<RemoteVectorEnv> env;

  explicit Connection(const RunOptions& o) {
    if (o.connect.empty()) throw std::invalid_argument("no server to connect to (--connect)");
    if (o.envs < 1) throw std::invalid_argument("--envs must be at least 1");
    std::vector<Client*> raw;
    for (const auto& endpoint : o.connect) {
      clients.push_back(std::make_unique<Client>(endpoint, client_options(o)));
      raw.push_back(clients.back().get());
    }
    // Same-step autoreset: an ended copy's last observation arrives beside the new first one.
    env = std::make_unique<RemoteVectorEnv>(raw, o.config, o.envs, o.seed,
                                            v1::AUTORESET_MODE_SAME_STEP);
  }
};

// The agent, fresh or from a checkpoint whose algorithm and observation must match.
// `used` receives the parameters in force (each agent's defaults included), for checkpoints.
std::unique_ptr<Agent> make_agent(const RunOptions& o, const v1::EnvSpec& spec, int copies,
                                  const nn::CheckpointReader* reader, Parameters* used = nullptr) {
  AgentOptions ao;
  ao.spec = spec;
  ao.num_copies = copies;
  ao.seed = o.seed;
  if (reader) {
    const std::string& algo = reader->get("algorithm");
    if (algo != o.algo)
      throw nn::CheckpointError(reader->path() + ": checkpoint of algorithm '" + algo + "', not '" +
                                o.algo + "'");
    if (reader->get("observation_shape") != shape_text(spec))
      throw nn::CheckpointError(reader->path() + ": checkpoint for observations " +
                                reader->get("observation_shape") + ", the environment gives " +
                                shape_text(spec));
    // The checkpoint's parameters (its architecture among them), then the command line's.
    ao.parameters = Parameters::parse(reader->get("parameters"));
    for (const auto& [k, v] : o.parameters.given()) ao.parameters.set(k, v);
  } else {
    ao.parameters = o.parameters;
  }
  auto agent = default_registry().make(o.algo, ao);
  if (reader) agent->load(*reader);
  if (used) *used = ao.parameters;
  return agent;
}

// An output file (`flag` names it) checked before the work that fills it: a run must not
// train for an hour, or evaluate every episode, to fail on a path at the end.
void check_writable(const std::string& path, const std::string& flag) {
  if (path.empty()) return;
  namespace fs = std::filesystem;
  const fs::path p(path);
  const fs::path dir = p.has_parent_path() ? p.parent_path() : fs::path(".");
  std::error_code ec;
  if (fs::is_directory(p, ec))
    throw std::invalid_argument(flag + " " + path + ": is a directory, not a file");
  if (fs::exists(p, ec) && !fs::is_regular_file(p, ec)) {  // /dev/stdout, a pipe: written in place
    if (::access(path.c_str(), W_OK) != 0)
      throw std::invalid_argument(flag + " " + path + ": cannot write to it");
    return;
  }
  if (!fs::is_directory(dir, ec))
    throw std::invalid_argument(flag + " " + path + ": no directory " + dir.string());
  if (::access(dir.c_str(), W_OK) != 0)
    throw std::invalid_argument(flag + " " + path + ": cannot write in " + dir.string());
}

std::unique_ptr<nn::CheckpointReader> read_checkpoint(const std::string& path) {
  return path.empty() ? nullptr : std::make_unique<nn::CheckpointReader>(path);
}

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

// The "actions:" line of an evaluation.
std::string describe(const ActionChoice& c) {
  if (c.most_likely) return "the most likely (--deterministic)";
  if (c.temperature == 1.0) return "sampled";
  char text[64];
  std::snprintf(text, sizeof text, "sampled at temperature %g", c.temperature);
  return text;
}

}  // namespace

Registry& default_registry() {
  static Registry* r = [] {
    auto* reg = new Registry;
    register_builtin_agents(*reg);
    return reg;
  }();
  return *r;
}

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
  } catch (...) {
    // Whatever went wrong, what was learned up to the last step is kept.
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

// The caption under a film's frame: who plays, the step, the dirt cleaned so far, the return.
std::string film_caption(const std::string& algo, const Info& info) {
  char text[160];
  std::snprintf(text, sizeof text, "%s  step %u  dirt cleaned %u/%u (%.1f%%)  return %.1f",
                algo.c_str(), info.steps, info.cleaned, info.initial_dirt,
                100.0 * info.dirt_cleaned, info.episode_return);
  return text;
}

// Films the episode of `seed` for people to watch: the Figure 3 view before every step and
// after the last, each with its caption. Autoreset is disabled so the last frame shows the
// ended episode.
void record_episode(const RunOptions& o, std::ostream& out) {
  Client client(o.connect.front(), client_options(o, " (recording)"));
  RunOptions one = o;
  one.envs = 1;
  RemoteVectorEnv env(client, o.config, 1, o.seed, v1::AUTORESET_MODE_DISABLED);
  const auto reader = read_checkpoint(o.load);
  auto agent = make_agent(one, env.spec(), 1, reader.get());
  agent->set_training(false);
  agent->set_action_choice(o.choice);
  record::RecorderOptions ro;
  ro.max_frames = o.record_frames;
  ro.captions = true;
  record::EpisodeRecorder recorder(o.record, ro);
  auto film = [&](const Info& info) {
    const Rendered r = env.render(0, v1::RENDER_FORMAT_RGB);
    recorder.add_frame(r.height, r.width,
                       {reinterpret_cast<const std::uint8_t*>(r.data.data()), r.data.size()},
                       film_caption(o.algo, info));
  };
  const std::size_t size = env.observation_size();
  const Batch& first = env.reset(o.seed);
  std::vector<std::uint8_t> current = first.observations, actions(1);
  Info last = first.infos.front();
  film(last);
  const std::uint64_t bound = std::uint64_t{env.spec().max_steps()} + 1;
  for (std::uint64_t step = 0; step < bound && !recorder.truncated(); ++step) {
    const Observations obs{current, 1, size};
    agent->act(obs, actions);
    const Batch& b = env.step(actions);
    agent->observe(Transition{obs, actions, b.rewards, b.terminated, b.truncated,
                              Observations{b.observations, 1, size}});
    current = b.observations;
    last = b.infos.front();
    film(last);
    if (b.terminated.front() || b.truncated.front()) break;
  }
  recorder.finish();
  char line[256];
  std::snprintf(line, sizeof line,
                "recorded %d frames of the episode of seed %llu to %s%s: cleaned %u of %u in %u "
                "steps\n",
                recorder.frames(), static_cast<unsigned long long>(o.seed), o.record.c_str(),
                recorder.truncated() ? " (cut at --record-frames)" : "", last.cleaned,
                last.initial_dirt, last.steps);
  out << line;
}

std::vector<EpisodeResult> run_eval(const RunOptions& o, std::ostream& out) {
  if (o.episodes < 1) throw std::invalid_argument("--episodes must be at least 1");
  check_writable(o.csv, "--csv");
  check_writable(o.record, "--record");
  RunOptions eo = o;
  eo.envs = std::min(o.envs, o.episodes);
  Connection c(eo);
  const auto reader = read_checkpoint(o.load);
  auto agent = make_agent(eo, c.env->spec(), c.env->num_copies(), reader.get());
  if (agent->learns() && o.load.empty())
    out << "note: evaluating an untrained " << o.algo << " (no --load)\n";
  agent->set_action_choice(o.choice);
  if (agent->learns()) out << "actions: " << describe(o.choice) << "\n";
  const auto results = evaluate(*agent, *c.env, o.episodes, o.seed);
  if (!o.csv.empty()) write_episode_csv(o.csv, o.algo, results);
  print_summary(out, o.algo, results);
  if (!o.record.empty()) record_episode(o, out);
  return results;
}

}  // namespace svc::agent
