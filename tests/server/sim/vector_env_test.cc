// Vector environments: copy i of seed s is the environment of seed s + i (or, reset with one
// seed per copy, of that seed), the N observations lie in one buffer, and the three autoreset
// modes behave as Gymnasium 1.x's.
#include "svc/sim/vector_env.h"

#include <algorithm>
#include <catch2/catch.hpp>
#include <cstring>
#include <span>
#include <string>
#include <vector>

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

namespace {

// Steps `vec` and a fresh Env seeded `seed` with the same actions, copy `copy` against it.
void require_episode_of_seed(VectorEnv& vec, int copy, std::uint64_t seed) {
  Env single(vec.config(), seed);
  single.reset();
  CAPTURE(copy, seed);
  const auto observation = [&] {
    return vec.observations().subspan(copy * vec.observation_size(), vec.observation_size());
  };
  REQUIRE(same_bytes(observation(), single.observation()));
  REQUIRE(vec.infos()[copy] == single.stats());
  Random policy(seed);
  for (int t = 0; t < 25; ++t) {
    std::vector<std::uint8_t> actions(vec.size(), kDown);
    actions[copy] = static_cast<std::uint8_t>(policy.below(4));
    vec.step(actions);
    const StepOutcome out = single.step(actions[copy]);
    REQUIRE(vec.rewards()[copy] == static_cast<float>(out.reward));
    REQUIRE(same_bytes(observation(), single.observation()));
    REQUIRE(vec.infos()[copy] == single.stats());
  }
}

}  // namespace

TEST_CASE("reset with one seed per copy gives each the episode of an Env of that seed",
          "[vector]") {
  const Config config = small_config();
  VectorEnv vec(config, 4, 100);
  vec.reset();
  step_all(vec, kDown);

  const std::vector<std::uint64_t> seeds = {50, 7, 123456789, ~std::uint64_t{0}};
  const int copies[] = {3, 0, 2, 1};
  for (std::size_t k = 0; k < seeds.size(); ++k) {
    vec.reset(seeds, copies);
    CHECK(vec.rewards()[copies[k]] == 0.0f);
    require_episode_of_seed(vec, copies[k], seeds[k]);
  }
  // Without copies, copy k takes seeds[k].
  for (int k = 0; k < 4; ++k) {
    vec.reset(seeds, {});
    require_episode_of_seed(vec, k, seeds[k]);
  }
  // The copies not listed go on where they were.
  vec.reset(seeds, {});
  step_all(vec, kDown);
  const std::vector<std::uint8_t> before(vec.observations().begin(), vec.observations().end());
  const auto steps_of_1 = vec.infos()[1].steps;
  const std::uint64_t two[] = {9, 10};
  const int some[] = {2, 0};
  vec.reset(two, some);
  CHECK(vec.infos()[1].steps == steps_of_1);
  CHECK(same_bytes(vec.observations().subspan(vec.observation_size(), vec.observation_size()),
                   std::span(before).subspan(vec.observation_size(), vec.observation_size())));
  require_episode_of_seed(vec, 2, 9);
}

TEST_CASE("reset with per-copy seeds rejects a bad index or count and changes nothing",
          "[vector]") {
  VectorEnv vec(small_config(), 3, 1);
  vec.reset();
  step_all(vec, kDown);
  step_all(vec, kDown);
  const std::vector<std::uint8_t> before(vec.observations().begin(), vec.observations().end());
  const std::vector<EpisodeStats> infos_before(vec.infos().begin(), vec.infos().end());
  const auto unchanged = [&] {
    CHECK(same_bytes(vec.observations(), before));
    CHECK(std::equal(infos_before.begin(), infos_before.end(), vec.infos().begin()));
  };
  const auto require_error = [&](std::span<const std::uint64_t> seeds, std::span<const int> copies,
                                 Error::Kind kind, const std::string& field,
                                 const std::string& says) {
    try {
      vec.reset(seeds, copies);
      FAIL("the reset was accepted");
    } catch (const Error& e) {
      CHECK(e.kind() == kind);
      CHECK(e.field() == field);
      CHECK_THAT(std::string(e.what()), Catch::Contains(says));
    }
    unchanged();
  };

  const std::uint64_t two[] = {5, 6}, three[] = {5, 6, 7}, four[] = {5, 6, 7, 8};
  // A bad index after good ones: not even the good ones are reset.
  const int good_then_bad[] = {0, 3}, negative[] = {-1, 1};
  require_error(two, good_then_bad, Error::Kind::kNotFound, "copies[1]", "no copy 3 in 3 copies");
  require_error(two, negative, Error::Kind::kNotFound, "copies[0]", "no copy -1 in 3 copies");
  require_error(two, {}, Error::Kind::kInvalidArgument, "seeds",
                "expected one seed per copy (3), got 2");
  require_error(four, {}, Error::Kind::kInvalidArgument, "seeds",
                "expected one seed per copy (3), got 4");
  const int one[] = {1};
  require_error(three, one, Error::Kind::kInvalidArgument, "seeds",
                "expected one seed per entry of copies (1), got 3");
}
