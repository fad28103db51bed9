#include "run.h"

#include <cstdio>
#include <fstream>
#include <memory>
#include <ostream>
#include <stdexcept>

#include "summary.h"
#include "svc/client/client.h"
#include "svc/client/vector_env.h"
#include "svc/nn/checkpoint.h"
#include "svc/record/episode_recorder.h"

namespace svc::agent {
namespace {

// The clients and the vector handle spread over them.
struct Connection {
  std::vector<std::unique_ptr<Client>> clients;
  std::unique_ptr<RemoteVectorEnv> env;

  explicit Connection(const RunOptions& o) {
    if (o.connect.empty()) throw std::invalid_argument("no server to connect to (--connect)");
    if (o.envs < 1) throw std::invalid_argument("--envs must be at least 1");
    std::vector<Client*> raw;
    for (const auto& endpoint : o.connect) {
      ClientOptions co;
      co.client_name = "svc-agent " + o.algo;
      clients.push_back(std::make_unique<Client>(endpoint, co));
      raw.push_back(clients.back().get());
    }
    // Same-step autoreset: an ended copy's last observation arrives beside the new first one,
    // which is what bootstrapping a truncated episode needs.
    env = std::make_unique<RemoteVectorEnv>(raw, o.config, o.envs, o.seed,
                                            v1::AUTORESET_MODE_SAME_STEP);
  }
};

std::string shape_text(const v1::EnvSpec& spec) {
  std::string s;
  for (auto d : spec.observation_shape()) {
    if (!s.empty()) s += 'x';
    s += std::to_string(d);
  }
  return s;
}

// The agent, fresh or from a checkpoint whose algorithm and observation must match.
// `used` receives the parameters in force (each agent's defaults included), for checkpoints.
std::unique_ptr<Agent> make_agent(const RunOptions& o, const v1::EnvSpec& spec, int copies,
                                  Parameters* used = nullptr) {
  AgentOptions ao;
  ao.spec = spec;
  ao.num_copies = copies;
  ao.seed = o.seed;
  std::unique_ptr<nn::CheckpointReader> reader;
  if (!o.load.empty()) {
    reader = std::make_unique<nn::CheckpointReader>(o.load);
    const std::string& algo = reader->get("algorithm");
    if (algo != o.algo)
      throw nn::CheckpointError(o.load + ": checkpoint of algorithm '" + algo + "', not '" +
                                o.algo + "'");
    if (reader->get("observation_shape") != shape_text(spec))
      throw nn::CheckpointError(o.load + ": checkpoint for observations " +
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

void save_checkpoint(const RunOptions& o, Agent& agent, const v1::EnvSpec& spec,
                     const Parameters& parameters) {
  nn::CheckpointWriter w;
  w.set("algorithm", o.algo);
  w.set("parameters", parameters.text());
  w.set("observation_shape", shape_text(spec));
  w.set("num_actions", std::to_string(spec.num_actions()));
  w.set("env_config", spec.config().ShortDebugString());
  agent.save(w);
  w.save(o.save);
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

Progress run_train(const RunOptions& o, std::ostream& out, const std::atomic<bool>* interrupted) {
  Connection c(o);
  const v1::EnvSpec& spec = c.env->spec();
  Parameters used;
  auto agent = make_agent(o, spec, c.env->num_copies(), &used);

  std::unique_ptr<std::ofstream> log;
  if (!o.log.empty()) {
    log = std::make_unique<std::ofstream>(o.log, std::ios::trunc);
    if (!*log) throw std::runtime_error(o.log + ": cannot open for writing");
    *log << "seconds,steps,steps_per_s,updates,updates_per_s,episodes,mean_return,"
            "mean_dirt_cleaned,mean_efficiency\n";
  }
  TrainOptions t;
  t.steps = o.steps;
  t.seed = o.seed;
  t.report_every_s = o.report_every_s;
  t.interrupted = interrupted;
  t.report = [&](const Progress& p) {
    char line[256];
    std::snprintf(line, sizeof line,
                  "[%s] steps %llu  %.0f steps/s  updates %llu (%.1f/s)  episodes %llu  "
                  "return %.2f  dirt_cleaned %.3f  efficiency %.3f\n",
                  o.algo.c_str(), static_cast<unsigned long long>(p.steps), p.steps_per_s,
                  static_cast<unsigned long long>(p.updates), p.updates_per_s,
                  static_cast<unsigned long long>(p.episodes), p.mean_return, p.mean_dirt_cleaned,
                  p.mean_efficiency);
    out << line << std::flush;
    if (log) {
      std::snprintf(line, sizeof line, "%.3f,%llu,%.1f,%llu,%.2f,%llu,%.6g,%.6g,%.6g\n", p.seconds,
                    static_cast<unsigned long long>(p.steps), p.steps_per_s,
                    static_cast<unsigned long long>(p.updates), p.updates_per_s,
                    static_cast<unsigned long long>(p.episodes), p.mean_return, p.mean_dirt_cleaned,
                    p.mean_efficiency);
      *log << line << std::flush;
    }
  };
  const Progress p = train(*agent, *c.env, t);
  if (interrupted && interrupted->load()) out << "interrupted: saving the checkpoint\n";
  if (!o.save.empty()) {
    save_checkpoint(o, *agent, spec, used);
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
  ClientOptions co;
  co.client_name = "svc-agent " + o.algo + " (recording)";
  Client client(o.connect.front(), co);
  RunOptions one = o;
  one.envs = 1;
  RemoteVectorEnv env(client, o.config, 1, o.seed, v1::AUTORESET_MODE_DISABLED);
  auto agent = make_agent(one, env.spec(), 1);
  agent->set_training(false);
  agent->set_deterministic(o.deterministic);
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
  RunOptions eo = o;
  eo.envs = std::min(o.envs, o.episodes);
  Connection c(eo);
  auto agent = make_agent(eo, c.env->spec(), c.env->num_copies());
  if (agent->learns() && o.load.empty())
    out << "note: evaluating an untrained " << o.algo << " (no --load)\n";
  agent->set_deterministic(o.deterministic);
  if (agent->learns())
    out << "actions: " << (o.deterministic ? "the most likely (--deterministic)" : "sampled")
        << "\n";
  const auto results = evaluate(*agent, *c.env, o.episodes, o.seed);
  if (!o.csv.empty()) write_episode_csv(o.csv, o.algo, results);
  print_summary(out, o.algo, results);
  if (!o.record.empty()) record_episode(o, out);
  return results;
}

}  // namespace svc::agent
