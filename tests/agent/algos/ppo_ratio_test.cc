// PPO's ratio pi_new(a|s) / pi_old(a|s) is 1 before the first optimiser step of a training:
// the weights that acted are the weights that update. It is only 1 if act() and the update
// shape the logits the same way - the wall mask, the STOP action, a forced STOP, the compass
// prior - so a mismatch there (a mask applied when acting and not in the minibatch) shows as
// a ratio away from 1 and clipped samples from the very first minibatch.
#include <algorithm>
#include <catch2/catch.hpp>

#include "stepped_world.h"
#include "svc/agent/ppo.h"

using namespace svc::agent;

TEST_CASE("ppo's first minibatch has ratio 1: act and update shape the logits alike") {
  constexpr int kCopies = 4, kSteps = 32;
  test::LocalServer server;
  svc::v1::EnvConfig config = server.options("ppo").config;
  // Walls end the episode and STOP is allowed: the mask, the fifth action and walled-in
  // forced STOPs all occur within the first rollout.
  config.set_collision(svc::v1::COLLISION_TERMINATE);
  svc::v1::EnvConfig with_compass = config;
  with_compass.set_observation(svc::v1::OBSERVATION_MODE_MEMORY);
  with_compass.set_memory_compass(1);
  struct Case {
    const char* name;
    bool compass;  // the memory observation with the compass, which the prior needs
    std::vector<std::string> params;
  };
  const Case cases[] = {{"the four moves", false, {"with_stop=0"}},
                        {"with STOP", false, {"with_stop=1"}},
                        {"the compass prior, first tied move only",
                         true,
                         {"with_stop=1", "compass_prior=3", "compass_ties=1"}},
                        {"the compass prior", true, {"with_stop=1", "compass_prior=3"}}};
  // The first rollout's actions of a learner, and its first minibatch's ratio statistics.
  auto first_update = [&](const Case& c, const std::vector<std::string>& params) {
    test::SteppedWorld world(server, c.compass ? with_compass : config, kCopies, 3);
    AgentOptions o;
    o.spec = world.env.spec();
    o.num_copies = kCopies;
    o.seed = 1;
    o.parameters.set("n_steps=" + std::to_string(kSteps));
    for (const auto& p : params) o.parameters.set(p);
    auto agent = default_registry().make("ppo", o);
    // kSteps + 1 steps: the first rollout is complete and its update runs in the learn()
    // of the next step, as in the trainer.
    std::vector<std::uint8_t> actions(kCopies), taken;
    for (int t = 0; t <= kSteps; ++t) {
      world.step(agent.get(), actions);
      taken.insert(taken.end(), actions.begin(), actions.end());
    }
    agent->learn();
    REQUIRE(agent->updates() > 0);
    return std::pair{taken, dynamic_cast<const Ppo&>(*agent).first_minibatch()};
  };
  for (const auto& c : cases) {
    DYNAMIC_SECTION(c.name) {
      const auto [taken, ratio] = first_update(c, c.params);
      CAPTURE(ratio.approx_kl, ratio.clip_fraction);
      REQUIRE(ratio.clip_fraction == 0);
      REQUIRE(ratio.approx_kl < 1e-9);
      if (c.compass) {  // the prior did shape what it played: without it, other actions
        std::vector<std::string> without = c.params;
        std::replace(without.begin(), without.end(), std::string("compass_prior=3"),
                     std::string("compass_prior=0"));
        CHECK(first_update(c, without).first != taken);
      }
    }
  }
}
