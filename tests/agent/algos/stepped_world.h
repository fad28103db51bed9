// What several learner tests share: a real world stepped the way the trainer steps it, and a
// learner's whole state as its checkpoint message, to compare two learners bit for bit.
#pragma once

#include <cstdint>
#include <vector>

#include "server_fixture.h"
#include "svc/checkpoint/v1/checkpoint.pb.h"
#include "svc/nn/checkpoint.h"

namespace svc::agent::test {

struct SteppedWorld {
  svc::Client client;
  svc::RemoteVectorEnv env;
  int copies;
  std::vector<std::uint8_t> current, next;
  SteppedWorld(const LocalServer& server, const svc::v1::EnvConfig& config, int copies,
               std::uint64_t seed)
      : client(server.process.endpoint()),
        env(client, config, copies, seed, svc::v1::AUTORESET_MODE_SAME_STEP),
        copies(copies),
        current(env.reset(seed).observations) {}

  // One step as the trainer takes it (learning while the server steps); `agent` null
  // replays `actions` without an agent.
  void step(Agent* agent, std::vector<std::uint8_t>& actions) {
    const Observations obs{current, copies, env.observation_size()};
    if (agent) agent->act(obs, actions);
    env.send_step(actions);
    if (agent) agent->learn();
    const svc::Batch& b = env.receive_step();
    where_actions_led(b, env.observation_size(), next);
    if (agent)
      agent->observe(Transition{obs, actions, b.rewards, b.terminated, b.truncated,
                                Observations{next, copies, env.observation_size()}});
    current = b.observations;
  }
};

// Everything the agent would save, as the message (its update in flight, if any, joined).
inline svc::checkpoint::v1::Checkpoint state_of(Agent& agent) {
  svc::nn::CheckpointWriter w;
  agent.save(w);
  return w.message();
}

}  // namespace svc::agent::test
