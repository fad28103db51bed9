// a2c's update_lag=1 moves the update onto a second thread while the learner acts on the next
// rollout with the weights from before it. What it learns from a given stream of samples must
// not change: shown the same transitions, the lagged learner's actor, critic and optimiser
// are bit for bit the plain learner's after every update, and it acts with the plain
// learner's weights of one update before. A race between the two threads, or a rollout or
// shaping handed over at the wrong moment, breaks that equality.
#include <unistd.h>

#include <catch2/catch.hpp>
#include <cstdio>

#include "stepped_world.h"

using namespace svc::agent;
using svc::agent::test::state_of;
namespace pb = svc::checkpoint::v1;

namespace {

constexpr int kCopies = 4, kSteps = 8;

std::unique_ptr<Agent> make_a2c(const svc::v1::EnvSpec& spec, int lag, std::uint64_t seed = 7) {
  AgentOptions o;
  o.spec = spec;
  o.num_copies = kCopies;
  o.seed = seed;
  o.parameters.set("n_steps=" + std::to_string(kSteps));
  o.parameters.set("gae_lambda=0.95");
  o.parameters.set("lr_decay=1");  // the learning rate changes every step: its hand-over counts
  o.parameters.set("with_stop=1");
  o.parameters.set("update_lag=" + std::to_string(lag));
  return default_registry().make("a2c", o);
}

bool same_network(const pb::Checkpoint& a, const std::string& name_a, const pb::Checkpoint& b,
                  const std::string& name_b) {
  return a.networks().at(name_a).SerializeAsString() == b.networks().at(name_b).SerializeAsString();
}

}  // namespace

TEST_CASE(
    "a lagged a2c learns exactly what a2c learns from the same samples, acting one update behind") {
  test::LocalServer server;
  svc::v1::EnvConfig config = server.options("a2c").config;
  // Walls end episodes and STOP is allowed: masks, the fifth action and forced STOPs all
  // go through the hand-over.
  config.set_collision(svc::v1::COLLISION_TERMINATE);
  config.set_max_steps(30);
  test::SteppedWorld world(server, config, kCopies, 3);
  auto plain = make_a2c(world.env.spec(), 0);
  auto lagged = make_a2c(world.env.spec(), 1);
  REQUIRE(same_network(state_of(*plain), "actor", state_of(*lagged), "acting_actor"));

  constexpr int kTotal = 6 * kSteps + 1;
  std::vector<std::uint8_t> actions(kCopies);
  pb::Checkpoint before = state_of(*plain);  // the plain learner's state one update ago
  int updates_checked = 0;
  for (int t = 0; t < kTotal; ++t) {
    const double progress = static_cast<double>(t) / kTotal;
    plain->set_training_progress(progress);
    lagged->set_training_progress(progress);
    const std::uint64_t plain_updates = plain->updates();
    world.step({plain.get(), lagged.get()}, actions);  // the lagged one learns from plain's actions
    if (plain->updates() != plain_updates) {
      const pb::Checkpoint now = state_of(*plain), lag = state_of(*lagged);  // joins its update
      CAPTURE(t);
      REQUIRE(lagged->updates() == plain->updates());
      REQUIRE(same_network(lag, "actor", now, "actor"));
      REQUIRE(same_network(lag, "critic", now, "critic"));
      REQUIRE(lag.optimizers().at("optimizer").SerializeAsString() ==
              now.optimizers().at("optimizer").SerializeAsString());
      REQUIRE(same_network(lag, "acting_actor", before, "actor"));
      REQUIRE_FALSE(same_network(now, "actor", before, "actor"));  // it did learn
      before = now;
      ++updates_checked;
    }
  }
  REQUIRE(updates_checked == 6);
}

TEST_CASE(
    "update_lag is 0 or 1 and a2c's only, and checkpoints with or without the lag load into "
    "either") {
  test::LocalServer server;
  svc::Client client(server.process.endpoint());
  svc::RemoteVectorEnv env(client, server.options("a2c").config, kCopies, 3);
  CHECK_THROWS_WITH(make_a2c(env.spec(), 2), Catch::Contains("update_lag is 0"));
  CHECK_THROWS_WITH(make_a2c(env.spec(), -1), Catch::Contains("update_lag is 0"));
  AgentOptions o;
  o.spec = env.spec();
  o.num_copies = kCopies;
  o.parameters.set("update_lag=1");
  CHECK_THROWS_WITH(default_registry().make("ppo", o), Catch::Contains("update_lag is a2c's"));

  // A plain checkpoint into a lagged learner: it acts with the actor it loaded.
  auto plain = make_a2c(env.spec(), 0);
  auto lagged = make_a2c(env.spec(), 1);
  const std::string path = "/tmp/svc_update_lag_test_" + std::to_string(::getpid()) + ".ckpt";
  {
    svc::nn::CheckpointWriter w;
    plain->save(w);
    w.save(path);
  }
  auto other = make_a2c(env.spec(), 1, 99);  // another seed: the weights come from the file
  other->load(svc::nn::CheckpointReader(path));
  const pb::Checkpoint s = state_of(*other);
  CHECK(same_network(s, "acting_actor", state_of(*plain), "actor"));
  CHECK(same_network(s, "actor", state_of(*plain), "actor"));
  // And a lagged one into a plain learner: its acting copy is not needed and not asked for.
  {
    svc::nn::CheckpointWriter w;
    lagged->save(w);
    w.save(path);
  }
  auto back = make_a2c(env.spec(), 0, 99);
  back->load(svc::nn::CheckpointReader(path));
  CHECK(same_network(state_of(*back), "actor", state_of(*lagged), "actor"));
  CHECK(state_of(*back).networks().count("acting_actor") == 0);
  std::remove(path.c_str());
}
