// PPO's ratio pi_new(a|s) / pi_old(a|s) is 1 before the first optimiser step of a training:
// the weights that acted are the weights that update. It is only 1 if act() and the update
// shape the logits the same way - the wall mask, the STOP action, a forced STOP - so a
// mismatch there (a mask applied when acting and not in the minibatch) shows as a ratio away
// from 1 and clipped samples from the very first minibatch.
#include <catch2/catch.hpp>

#include "server_fixture.h"
#include "svc/agent/ppo.h"

using namespace svc::agent;

TEST_CASE("ppo's first minibatch has ratio 1: act and update shape the logits alike") {
  constexpr int kCopies = 4, kSteps = 32;
  test::LocalServer server;
  svc::v1::EnvConfig config = server.options("ppo").config;
  // Walls end the episode and STOP is allowed: the mask, the fifth action and walled-in
  // forced STOPs all occur within the first rollout.
  config.set_collision(svc::v1::COLLISION_TERMINATE);
  for (const bool with_stop : {false, true}) {
    DYNAMIC_SECTION("with_stop " << with_stop) {
      svc::Client client(server.process.endpoint());
      svc::RemoteVectorEnv env(client, config, kCopies, 3, svc::v1::AUTORESET_MODE_SAME_STEP);
      AgentOptions o;
      o.spec = env.spec();
      o.num_copies = kCopies;
      o.seed = 1;
      o.parameters.set("n_steps=" + std::to_string(kSteps));
      o.parameters.set(with_stop ? "with_stop=1" : "with_stop=0");
      auto agent = default_registry().make("ppo", o);
      std::vector<std::uint8_t> current = env.reset(3).observations, next, actions(kCopies);
      // kSteps + 1 steps: the first rollout is complete and its update runs in the learn()
      // of the next step, as in the trainer.
      for (int t = 0; t <= kSteps; ++t) {
        const Observations obs{current, kCopies, env.observation_size()};
        agent->act(obs, actions);
        env.send_step(actions);
        agent->learn();
        const svc::Batch& b = env.receive_step();
        where_actions_led(b, env.observation_size(), next);
        agent->observe(Transition{obs, actions, b.rewards, b.terminated, b.truncated,
                                  Observations{next, kCopies, env.observation_size()}});
        current = b.observations;
      }
      agent->learn();
      REQUIRE(agent->updates() > 0);
      const auto& ratio = dynamic_cast<const Ppo&>(*agent).first_minibatch();
      CAPTURE(ratio.approx_kl, ratio.clip_fraction);
      REQUIRE(ratio.clip_fraction == 0);
      REQUIRE(ratio.approx_kl < 1e-9);
    }
  }
}
