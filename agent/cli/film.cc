#include "film.h"

#include <cstdio>
#include <ostream>

#include "run_setup.h"
#include "svc/client/remote_vector_env.h"
#include "svc/record/episode_recorder.h"

namespace svc::agent {
namespace {

// The caption under a film's frame: who plays, the step, the dirt cleaned so far, the return.
std::string film_caption(const std::string& algo, const Info& info) {
  char text[160];
  std::snprintf(text, sizeof text, "%s  step %u  dirt cleaned %u/%u (%.1f%%)  return %.1f",
                algo.c_str(), info.steps, info.cleaned, info.initial_dirt,
                100.0 * info.dirt_cleaned, info.episode_return);
  return text;
}

}  // namespace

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

}  // namespace svc::agent
