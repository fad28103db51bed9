// clip_separately=1: the actor's and the critic's gradients are each clipped to max_grad_norm,
// so how large the value loss is (a wall or STOP costing tens of reward units) no longer sets
// the policy's step. Seen from outside: the actor learns the same from the same steps whatever
// weight the value loss has (vf_coef), which the global clip does not give. (One update: after
// it the advantages come from a critic that the weight did change.)
#include <catch2/catch.hpp>

#include "stepped_world.h"

using namespace svc::agent;
using svc::agent::test::state_of;

namespace {

constexpr int kCopies = 4, kSteps = 8;

// The actor's and the critic's weights after the first update of an a2c that replays `actions`.
struct Learned {
  std::string actor, critic;
};

Learned after_first_update(const test::LocalServer& server, bool separately, double vf_coef,
                           std::vector<std::vector<std::uint8_t>>& actions) {
  test::SteppedWorld world(server, server.options("a2c").config, kCopies, 3);
  AgentOptions o;
  o.spec = world.env.spec();
  o.num_copies = kCopies;
  o.seed = 7;
  o.parameters.set("n_steps=" + std::to_string(kSteps));
  o.parameters.set("clip_separately=" + std::to_string(separately ? 1 : 0));
  o.parameters.set("vf_coef=" + std::to_string(vf_coef));
  auto agent = default_registry().make("a2c", o);
  // The first learner's actions for all the others: the same transitions for each.
  const bool record = actions.empty();
  for (int t = 0; t <= kSteps; ++t) {
    std::vector<std::uint8_t> acted(kCopies);
    if (record) {
      world.step(agent.get(), acted);
      actions.push_back(acted);
    } else {
      world.replay(agent.get(), actions[static_cast<std::size_t>(t)]);  // its own choice not taken
    }
  }
  REQUIRE(agent->updates() == 1);
  const auto s = state_of(*agent);
  return {s.networks().at("actor").SerializeAsString(),
          s.networks().at("critic").SerializeAsString()};
}

}  // namespace

TEST_CASE("clip_separately: the actor's steps do not depend on the value loss's weight") {
  test::LocalServer server;
  std::vector<std::vector<std::uint8_t>> actions;
  const Learned separate = after_first_update(server, true, 0.5, actions);
  const Learned separate_heavy = after_first_update(server, true, 50.0, actions);
  CHECK(separate.actor == separate_heavy.actor);
  CHECK(separate.critic != separate_heavy.critic);  // the weight did reach the critic

  const Learned global = after_first_update(server, false, 0.5, actions);
  const Learned global_heavy = after_first_update(server, false, 50.0, actions);
  CHECK(global.actor != global_heavy.actor);  // one norm: the critic's gradient scales both
  CHECK(global.actor != separate.actor);
}
