// A learner's checkpoint holds all it learns from: an agent loaded from it and shown the
// same environment steps acts and learns exactly as the one that saved it - same actions,
// same updates, bit-identical weights, optimiser state, generators and replay memory. And a
// checkpoint that is corrupt, truncated or of another architecture changes nothing.
#include <google/protobuf/util/message_differencer.h>
#include <unistd.h>

#include <catch2/catch.hpp>
#include <filesystem>
#include <fstream>

#include "stepped_world.h"

using namespace svc::agent;
using svc::agent::test::state_of;
namespace fs = std::filesystem;

namespace {

constexpr int kCopies = 4;
constexpr std::uint64_t kSeed = 5;

std::string temp_path(const std::string& name) {
  return (fs::temp_directory_path() / ("svc_state_test_" + std::to_string(::getpid()) + "_" + name))
      .string();
}

// The world of these tests, the same maps for every learner.
struct World : test::SteppedWorld {
  World(const test::LocalServer& server, const svc::v1::EnvConfig& config)
      : SteppedWorld(server, config, kCopies, kSeed) {}
};

// `name`: the algorithm, or "a2c update_lag=1" (its update in flight when saved).
std::unique_ptr<Agent> make(const std::string& name, const svc::v1::EnvSpec& spec,
                            std::uint64_t seed) {
  const std::string algo = name.substr(0, name.find(' '));
  AgentOptions o;
  o.spec = spec;
  o.num_copies = kCopies;
  o.seed = seed;
  if (algo == "svc-a2c") {  // learning from the 17th step on, a batch of 32 every 8th step
    o.parameters.set("warmup=64");
    o.parameters.set("memory=3000");
    o.parameters.set("batch=32");
  }
  // Mini-batches of 64 out of the 200 samples of four 50-step episodes: the pool is not empty
  // when the checkpoint is taken.
  if (algo == "reinforce") o.parameters.set("batch_steps=64");
  // Rollouts of 25 steps: two updates by the save (the second one from the learn() before
  // it), and none of a rollout in flight.
  if (algo == "ppo") o.parameters.set("n_steps=25");
  if (name != algo) o.parameters.set(name.substr(algo.size() + 1));
  return default_registry().make(algo, o);
}

bool same(const svc::checkpoint::v1::Checkpoint& a, const svc::checkpoint::v1::Checkpoint& b) {
  return google::protobuf::util::MessageDifferencer::Equals(a, b);
}

}  // namespace

TEST_CASE("A learner loaded from its checkpoint goes on bit for bit as the one that saved it") {
  test::LocalServer server;
  auto config = server.options("a2c").config;
  config.set_max_steps(50);
  for (const std::string algo : {"a2c", "a2c update_lag=1", "ppo", "reinforce", "svc-a2c"}) {
    DYNAMIC_SECTION(algo) {
      // 50 steps: every 50-step episode has just ended and a2c's rollout is complete, so
      // nothing in flight is lost; reinforce has learned its first mini-batches and keeps the rest.
      constexpr int kSaveAt = 50, kMore = 50;
      World first(server, config);
      auto original = make(algo, first.env.spec(), 1);
      std::vector<std::uint8_t> actions(kCopies);
      std::vector<std::vector<std::uint8_t>> taken;
      for (int t = 0; t < kSaveAt; ++t) {
        first.step(original.get(), actions);
        taken.push_back(actions);
      }
      const std::string path = temp_path(algo + ".ckpt");
      original->learn();  // what the last step completed, as the trainer does before a save
      {
        svc::nn::CheckpointWriter w;
        original->save(w);
        w.save(path);
      }
      const std::uint64_t updates_at_save = original->updates();
      REQUIRE(updates_at_save > 0);
      if (algo == "reinforce")  // samples still waiting for a mini-batch travel too
        REQUIRE(state_of(*original).sample_pools().at("pool").returns_size() > 0);

      // Another seed: every weight, generator and counter must come from the file.
      World second(server, config);
      auto loaded = make(algo, second.env.spec(), 99);
      REQUIRE_FALSE(same(state_of(*loaded), state_of(*original)));
      loaded->load(svc::nn::CheckpointReader(path));
      REQUIRE(same(state_of(*loaded), state_of(*original)));
      for (auto& a : taken) second.step({}, a);  // the same world, step for step

      std::vector<std::uint8_t> loaded_actions(kCopies);
      for (int t = 0; t < kMore; ++t) {
        first.step(original.get(), actions);
        second.step(loaded.get(), loaded_actions);
        REQUIRE(loaded_actions == actions);
      }
      REQUIRE(original->updates() > updates_at_save);
      REQUIRE(loaded->updates() == original->updates());
      REQUIRE(same(state_of(*loaded), state_of(*original)));
      fs::remove(path);
    }
  }
}

TEST_CASE("A corrupt, truncated or mismatched checkpoint is refused and changes nothing") {
  test::LocalServer server;
  const auto config = server.options("a2c").config;
  World world(server, config);
  for (const std::string algo : {"a2c", "ppo", "reinforce", "svc-a2c"}) {
    DYNAMIC_SECTION(algo) {
      const std::string path = temp_path(algo + "_bad.ckpt");
      {
        auto saved = make(algo, world.env.spec(), 1);
        svc::nn::CheckpointWriter w;
        saved->save(w);
        w.save(path);
      }
      std::ifstream in(path, std::ios::binary);
      const std::string good{std::istreambuf_iterator<char>(in), {}};
      auto target = make(algo, world.env.spec(), 2);
      const auto before = state_of(*target);
      auto refused = [&](const std::string& bytes, const std::string& why) {
        std::ofstream(path, std::ios::binary | std::ios::trunc) << bytes;
        REQUIRE_THROWS_WITH(target->load(svc::nn::CheckpointReader(path)), Catch::Contains(why));
        REQUIRE(same(state_of(*target), before));
      };
      refused(good.substr(0, good.size() / 2), "truncated");
      refused(good.substr(0, good.size() - 1), "truncated");
      std::string flipped = good;
      flipped[good.size() / 3] ^= 0x01;
      refused(flipped, "checksum");

      // Another architecture: an agent with a smaller first layer.
      std::ofstream(path, std::ios::binary | std::ios::trunc) << good;
      AgentOptions o;
      o.spec = world.env.spec();
      o.num_copies = kCopies;
      o.parameters.set("hidden1=32");
      if (algo == "svc-a2c") o.parameters.set("memory=3000");
      auto narrow = default_registry().make(algo, o);
      const auto narrow_before = state_of(*narrow);
      REQUIRE_THROWS_WITH(narrow->load(svc::nn::CheckpointReader(path)),
                          Catch::Contains("architecture mismatch"));
      REQUIRE(same(state_of(*narrow), narrow_before));
      fs::remove(path);
    }
  }
}
