#include "training_checkpoint.h"

#include <google/protobuf/text_format.h>

#include "run.h"
#include "svc/checkpoint/v1/checkpoint.pb.h"

namespace svc::agent {

std::string shape_text(const v1::EnvSpec& spec) {
  std::string s;
  for (auto d : spec.observation_shape()) {
    if (!s.empty()) s += 'x';
    s += std::to_string(d);
  }
  return s;
}

void save_training_checkpoint(const RunOptions& o, Agent& agent, const v1::EnvSpec& spec,
                              const Parameters& parameters, const RunState* state) {
  nn::CheckpointWriter w;
  w.set("algorithm", o.algo);
  w.set("parameters", parameters.text());
  w.set("observation_shape", shape_text(spec));
  w.set("num_actions", std::to_string(spec.num_actions()));
  // The configuration in force, for people; and the one asked for, which a resumed run asks
  // for again (the spec's leaves a map file's bytes out).
  w.set("env_config", spec.config().ShortDebugString());
  w.set("env_request", o.config.ShortDebugString());
  w.set("envs", std::to_string(o.envs));
  w.set("seed", std::to_string(o.seed));
  agent.save(w);
  if (state) {
    checkpoint::v1::TrainingRun& run = *w.message().mutable_run();
    run.set_steps(state->steps);
    run.set_target_steps(o.steps);
    run.set_seconds(state->seconds);
    run.set_episodes(state->window.total());
    run.set_dropped_episodes(state->dropped_episodes);
    run.set_reconnects(state->reconnects);
    for (const Info& i : state->window.recent()) {
      auto& e = *run.add_recent();
      e.set_episode_return(i.episode_return);
      e.set_dirt_cleaned(i.dirt_cleaned);
      e.set_efficiency(i.efficiency);
    }
  }
  w.save(o.save);
}

RunState run_state_of(const nn::CheckpointReader& r) {
  if (!r.message().has_run())
    throw nn::CheckpointError(r.path() +
                              ": not written by a training run (no run state to resume); "
                              "--load starts a new run from its weights");
  const checkpoint::v1::TrainingRun& run = r.message().run();
  RunState s;
  s.steps = run.steps();
  s.seconds = run.seconds();
  s.dropped_episodes = run.dropped_episodes();
  s.reconnects = run.reconnects();
  std::deque<Info> recent;
  for (const auto& e : run.recent()) {
    Info i;
    i.episode_return = e.episode_return();
    i.dirt_cleaned = e.dirt_cleaned();
    i.efficiency = e.efficiency();
    recent.push_back(i);
  }
  if (recent.size() > run.episodes())
    throw nn::CheckpointError(r.path() + ": run state lists more recent episodes than it had");
  s.window.restore(std::move(recent), run.episodes());
  return s;
}

RunSettings run_settings_of(const nn::CheckpointReader& r) {
  RunSettings s;
  s.algo = r.get("algorithm");
  try {
    s.envs = std::stoi(r.get("envs"));
    s.seed = std::stoull(r.get("seed"));
  } catch (const std::logic_error&) {
    throw nn::CheckpointError(r.path() + ": unreadable envs or seed in the checkpoint");
  }
  run_state_of(r);  // a training run's checkpoint, or a clear error
  s.target_steps = r.message().run().target_steps();
  if (!google::protobuf::TextFormat::ParseFromString(r.get("env_request"), &s.config))
    throw nn::CheckpointError(r.path() + ": unreadable environment configuration");
  return s;
}

}  // namespace svc::agent
