#include "svc/agent/evaluator.h"

#include <algorithm>
#include <stdexcept>

#include "learner_inputs.h"
#include "svc/agent/features.h"
#include "svc/agent/observation_queries.h"

namespace svc::agent {

std::vector<EpisodeResult> evaluate(Agent& agent, RemoteVectorEnv& env, int episodes,
                                    std::uint64_t seed) {
  if (env.spec().autoreset() != v1::AUTORESET_MODE_SAME_STEP)
    throw std::invalid_argument("evaluate: the vector environment must use same-step autoreset");
  agent.set_training(false);
  const int copies = env.num_copies();
  const std::size_t size = env.observation_size();
  std::vector<EpisodeResult> results;
  std::vector<std::uint8_t> current, next, actions(copies);
  // With the memory observation, its layout: where the summaries are.
  const bool memory = env.spec().config().observation() == v1::OBSERVATION_MODE_MEMORY;
  Parameters defaults;
  const FeatureSpec layout = memory ? feature_spec(env.spec(), defaults, 1) : FeatureSpec{};

  for (int first = 0; first < episodes; first += copies) {
    const int in_round = std::min(copies, episodes - first);
    current = env.reset(seed + static_cast<std::uint64_t>(first)).observations;
    std::vector<int> done(copies, 0);
    std::vector<EpisodeResult> round(in_round);
    int remaining = in_round;
    // Every episode ends by max_steps at the latest; the bound only guards a broken server.
    const std::uint64_t bound =
        std::uint64_t{env.spec().max_steps() ? env.spec().max_steps() : 20000} + 1;
    for (std::uint64_t step = 0; remaining > 0 && step < bound; ++step) {
      const Observations obs{current, copies, size};
      agent.act(obs, actions);
      const Batch& b = env.step(actions);
      where_actions_led(b, size, next);
      for (std::size_t k = 0; k < b.final_copies.size(); ++k) {
        const int c = b.final_copies[k];
        if (c < in_round && !done[c]) {
          done[c] = 1;
          --remaining;
          EpisodeResult& r = round[c];
          r = {seed + static_cast<std::uint64_t>(first + c), b.final_infos[k]};
          r.truncated = b.truncated[c] != 0;
          if (memory) {
            // `next` holds where the last action led: the episode's final observation.
            const auto left = memory_summaries(std::span<const std::uint8_t>(next).subspan(
                                                   size * static_cast<std::size_t>(c), size),
                                               layout);
            r.known_dirt_end = left.known_dirt;
            r.frontier_end = left.frontier;
          }
        }
      }
      agent.observe(Transition{obs, actions, b.rewards, b.terminated, b.truncated,
                               Observations{next, copies, size}});
      current = b.observations;
    }
    if (remaining > 0) throw std::runtime_error("evaluate: an episode did not end by max_steps");
    results.insert(results.end(), round.begin(), round.end());
  }
  return results;
}

}  // namespace svc::agent
