// Vector environments: copy i of seed s is the environment of seed s + i, the N observations
// lie in one buffer, and the three autoreset modes behave as Gymnasium 1.x's.
#include "svc/sim/vector_env.h"

#include <catch2/catch.hpp>
#include <cstring>

#include "sim_test_util.h"
#include "svc/sim/error.h"

using namespace svc::sim;
using namespace svc::sim::test;

namespace {

Config small_config() {
  Config config;
  config.height = 12;
  config.width = 12;
  config.max_steps = 30;
  config.collision = Collision::kBump;
  return config;
}

bool same_bytes(std::span<const std::uint8_t> a, std::span<const std::uint8_t> b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size()) == 0;
}

// Steps until copy 0 ends, with every copy moving DOWN (the STOP action ends at once).
void step_all(VectorEnv& vec, std::uint8_t action) {
  std::vector<std::uint8_t> actions(vec.size(), action);
  vec.step(actions);
}

}  // namespace

TEST_CASE("copy i of a vector env seeded s is the env seeded s + i", "[vector]") {
  const Config config = small_config();
  VectorEnv vec(config, 4, 100);
  vec.reset();
  std::vector<std::unique_ptr<Env>> singles;
  for (int i = 0; i < 4; ++i) {
    singles.push_back(std::make_unique<Env>(config, 100 + i));
    singles.back()->reset();
  }
  Random policy(1);
  for (int t = 0; t < 25; ++t) {
    std::vector<std::uint8_t> actions(4);
    for (auto& a : actions) a = static_cast<std::uint8_t>(policy.below(4));
    vec.step(actions);
    for (int i = 0; i < 4; ++i) {
      const StepOutcome out = singles[i]->step(actions[i]);
      REQUIRE(vec.rewards()[i] == static_cast<float>(out.reward));
      REQUIRE(
          same_bytes(vec.observations().subspan(i * vec.observation_size(), vec.observation_size()),
                     singles[i]->observation()));
      REQUIRE(vec.infos()[i] == singles[i]->stats());
    }
  }
  CHECK(vec.observations().size() == 4 * vec.observation_size());
}

TEST_CASE("next_step: the step after the end starts a new episode with reward 0", "[vector]") {
  VectorEnv vec(small_config(), 2, 5, Autoreset::kNextStep);
  vec.reset();
  step_all(vec, kStop);
  CHECK(vec.terminated()[0]);
  CHECK(vec.rewards()[0] < 0);
  std::vector<std::uint8_t> last(vec.observations().begin(), vec.observations().end());
  CHECK(vec.infos()[0].steps == 1);

  step_all(vec, kStop);  // ignored: this step resets
  CHECK_FALSE(vec.terminated()[0]);
  CHECK_FALSE(vec.truncated()[0]);
  CHECK(vec.rewards()[0] == 0.0f);
  CHECK(vec.infos()[0].steps == 0);
  CHECK_FALSE(same_bytes(vec.observations(), last));  // the second episode's first view

  Env fresh(small_config(), 5);
  fresh.reset();
  fresh.step(kStop);
  fresh.reset();
  CHECK(same_bytes(vec.observations().subspan(0, vec.observation_size()), fresh.observation()));
}

TEST_CASE("same_step: the ending step returns the new episode and keeps the last", "[vector]") {
  VectorEnv vec(small_config(), 3, 9, Autoreset::kSameStep);
  vec.reset();
  std::vector<std::uint8_t> actions = {kStop, kDown, kStop};
  vec.step(actions);
  CHECK(vec.terminated()[0]);
  CHECK_FALSE(vec.terminated()[1]);
  CHECK(vec.final_copies() == std::vector<int>{0, 2});
  CHECK(vec.final_info(0).steps == 1);
  CHECK(vec.infos()[0].steps == 0);  // already the next episode

  Env ended(small_config(), 9);
  ended.reset();
  ended.step(kStop);
  CHECK(same_bytes(vec.final_observation(0), ended.observation()));
  ended.reset();
  CHECK(same_bytes(vec.observations().subspan(0, vec.observation_size()), ended.observation()));

  std::vector<std::uint8_t> down(3, kDown);
  vec.step(down);
  CHECK(vec.final_copies().empty());
}

TEST_CASE("truncation autoresets like termination", "[vector]") {
  VectorEnv vec(small_config(), 1, 2, Autoreset::kSameStep);
  vec.reset();
  bool truncated = false;
  for (int t = 0; t < 30; ++t) {
    step_all(vec, static_cast<std::uint8_t>(t % 4));
    truncated = truncated || vec.truncated()[0];
  }
  CHECK(truncated);
  CHECK(vec.final_info(0).steps == 30);
}

TEST_CASE("disabled: an ended copy must be reset by the client", "[vector]") {
  VectorEnv vec(small_config(), 2, 1, Autoreset::kDisabled);
  vec.reset();
  std::vector<std::uint8_t> actions = {kStop, kDown};
  vec.step(actions);
  const auto steps_of_1 = vec.infos()[1].steps;
  try {
    vec.step(actions);
    FAIL("stepping an ended copy was accepted");
  } catch (const Error& e) {
    CHECK(e.kind() == Error::Kind::kFailedPrecondition);
    CHECK(e.field() == "actions[0]");
  }
  CHECK(vec.infos()[1].steps == steps_of_1);  // the rejected call moved no copy

  const int copies[] = {0};
  vec.reset(std::nullopt, copies);
  CHECK(vec.infos()[0].steps == 0);
  CHECK(vec.infos()[1].steps == steps_of_1);  // copy 1 was not reset
  CHECK_NOTHROW(vec.step(actions));
}

TEST_CASE("bad steps are rejected whole", "[vector]") {
  VectorEnv vec(small_config(), 3, 1);
  std::vector<std::uint8_t> three = {kDown, kDown, kDown};
  CHECK_THROWS_AS(vec.step(three), Error);  // before reset
  vec.reset();
  std::vector<std::uint8_t> two = {kDown, kDown};
  CHECK_THROWS_WITH(vec.step(two), Catch::Contains("expected one action per copy (3), got 2"));
  std::vector<std::uint8_t> bad = {kDown, 9, kDown};
  CHECK_THROWS_WITH(vec.step(bad), Catch::Contains("actions[1]"));
  CHECK(vec.infos()[0].steps == 0);
  const int out_of_range[] = {3};
  CHECK_THROWS_AS(vec.reset(std::nullopt, out_of_range), Error);
  CHECK_THROWS_AS(VectorEnv(small_config(), 0, 1), Error);
}

TEST_CASE("reset with a seed re-seeds copy i with seed + i", "[vector]") {
  VectorEnv vec(small_config(), 2, 1);
  vec.reset(50);
  Env single(small_config(), 51);
  single.reset();
  CHECK(same_bytes(vec.observations().subspan(vec.observation_size()), single.observation()));
}
