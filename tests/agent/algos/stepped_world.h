// What several learner tests share: a real world stepped the way the trainer steps it, and a
// learner's whole state as its checkpoint message, to compare two learners bit for bit.
#pragma once

#include <algorithm>
#include <catch2/catch.hpp>
#include <cstdint>
#include <initializer_list>
#include <set>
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

  // One step as the trainer takes it (learning while the server steps), shown alike to every
  // learner in `learners`: each acts on the current observations, the world takes the first
  // one's choice (left in `actions`), each learns and then observes where it led. With no
  // learners the world replays `actions` as given.
  void step(std::initializer_list<Agent*> learners, std::vector<std::uint8_t>& actions) {
    take(learners, actions, /*first_chooses=*/learners.size() > 0);
  }
  void step(Agent* agent, std::vector<std::uint8_t>& actions) {
    take({agent}, actions, /*first_chooses=*/true);
  }
  // `learner` acts as in step(), but the world takes `actions` (another learner's, say), and
  // those are what it learns from.
  void replay(Agent* learner, std::vector<std::uint8_t> actions) {
    take({learner}, actions, /*first_chooses=*/false);
  }

 private:
  // The learners must be distinct and not null: each acts, learns and observes once a step.
  void take(std::initializer_list<Agent*> learners, std::vector<std::uint8_t>& actions,
            bool first_chooses) {
    REQUIRE(std::find(learners.begin(), learners.end(), nullptr) == learners.end());
    REQUIRE(std::set<Agent*>(learners).size() == learners.size());
    const Observations obs{current, copies, env.observation_size()};
    std::vector<std::uint8_t> not_taken(actions.size());
    bool first = true;
    for (Agent* learner : learners) {
      learner->act(obs, first && first_chooses ? actions : not_taken);
      first = false;
    }
    env.send_step(actions);
    for (Agent* learner : learners) learner->learn();
    const svc::Batch& b = env.receive_step();
    where_actions_led(b, env.observation_size(), next);
    const Transition taken{obs,         actions,
                           b.rewards,   b.terminated,
                           b.truncated, Observations{next, copies, env.observation_size()}};
    for (Agent* learner : learners) learner->observe(taken);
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
