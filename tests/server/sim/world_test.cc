// Every row of the reward table (docs/world.md, Rewards and episode end), bump mode and truncation,
// on a map drawn by hand.
#include <catch2/catch.hpp>

#include "sim_test_util.h"
#include "svc/sim/error.h"

using namespace svc::sim;
using namespace svc::sim::test;

namespace {

// The robot starts at row 1, column 1. To its right: clean, dirt, heavy dirt; two dirt
// cells further away stay dirty unless a test cleans them.
const char* kCorridor =
    "##########\n"
    "#R.dB....#\n"
    "#........#\n"
    "#......d.#\n"
    "#........#\n"
    "#.......d#\n"
    "#........#\n"
    "##########\n";

}  // namespace

TEST_CASE("the start cell is visited and its dirt is not counted", "[world][reward]") {
  Env env(
      text_map_config("#########\n#Rd.....#\n#.......#\n#.......#\n#.......#\n"
                      "#.......#\n#.......#\n#########\n"));
  env.reset();
  CHECK(env.world().robot() == Position{1, 1});
  CHECK(env.world().cell(1, 1) == Cell::kVisited);
  CHECK(env.stats().initial_dirt == 1);
  CHECK(env.stats().visited_cells == 1);
  CHECK(env.stats().free_cells == 7 * 6);
}

TEST_CASE("entering each kind of cell gives the world's reward", "[world][reward]") {
  Env env(text_map_config(kCorridor));
  env.reset();
  REQUIRE(env.stats().initial_dirt == 3);

  SECTION("clean: -0.2, and it becomes visited") {
    auto out = env.step(kRight);
    CHECK(out.reward == Approx(-0.2));
    CHECK_FALSE(out.terminated);
    CHECK(env.world().cell(1, 2) == Cell::kVisited);
    CHECK(env.stats().wasted_moves == 1);
  }
  SECTION("dirt: +1, it is cleaned and becomes visited") {
    env.step(kRight);
    auto out = env.step(kRight);
    CHECK(out.reward == Approx(1.0));
    CHECK(env.world().cell(1, 3) == Cell::kVisited);
    CHECK(env.stats().cleaned == 1);
    CHECK(env.stats().dirt_left == 2);
    CHECK(env.stats().wasted_moves == 1);
  }
  SECTION("heavy dirt: -1, and it stays") {
    run(env, {kRight, kRight});
    auto out = env.step(kRight);
    CHECK(out.reward == Approx(-1.0));
    CHECK(env.world().cell(1, 4) == Cell::kHeavyDirt);
    CHECK(env.stats().heavy_entries == 1);
    CHECK(env.stats().wasted_moves == 2);
    CHECK_FALSE(out.terminated);
  }
  SECTION("visited: -0.2 - 0.1 x earlier visits, at least -1") {
    env.step(kRight);  // (1,2) visited once
    // Back and forth between the start (1,1) and (1,2): each entry finds one more
    // earlier visit of that cell.
    std::vector<double> rewards;
    for (int i = 0; i < 20; ++i) rewards.push_back(env.step(i % 2 == 0 ? kLeft : kRight).reward);
    CHECK(rewards[0] == Approx(-0.3));  // start cell: visited once before
    CHECK(rewards[1] == Approx(-0.3));  // (1,2): visited once before
    CHECK(rewards[2] == Approx(-0.4));  // start: twice before
    CHECK(rewards[3] == Approx(-0.4));
    CHECK(rewards[12] == Approx(-0.9));  // seven earlier visits
    CHECK(rewards[14] == Approx(-1.0));  // eight
    CHECK(rewards[16] == Approx(-1.0));  // nine, floored at -1
    CHECK(rewards[19] == Approx(-1.0));
  }
}

TEST_CASE("a wall ends the episode with -1 per dirt cell left", "[world][reward]") {
  Env env(text_map_config(kCorridor));
  env.reset();
  run(env, {kRight, kRight});  // cleans one of three
  auto out = env.step(kUp);
  CHECK(out.reward == Approx(-2.0));
  CHECK(out.terminated);
  CHECK_FALSE(out.truncated);
  CHECK(env.world().robot() == Position{1, 3});
  CHECK(env.stats().collisions == 1);
  CHECK(env.stats().episode_return == Approx(-0.2 + 1.0 - 2.0));
}

TEST_CASE("STOP ends the episode with -1 per dirt cell left", "[world][reward]") {
  Env env(text_map_config(kCorridor));
  env.reset();
  auto out = env.step(kStop);
  CHECK(out.reward == Approx(-3.0));
  CHECK(out.terminated);
  CHECK(env.stats().steps == 1);
  CHECK(env.stats().wasted_moves == 0);
}

TEST_CASE("penalties scale with the configured factor", "[world][reward]") {
  Config config = text_map_config(kCorridor);
  config.stop_penalty_per_dirt = -0.5;
  config.wall_penalty_per_dirt = -2.0;
  Env stop_env(config);
  stop_env.reset();
  CHECK(stop_env.step(kStop).reward == Approx(-1.5));
  Env wall_env(config);
  wall_env.reset();
  CHECK(wall_env.step(kLeft).reward == Approx(-6.0));
}

TEST_CASE("in bump mode a wall costs bump_penalty and the episode goes on", "[world][reward]") {
  Config config = text_map_config(kCorridor);
  config.collision = Collision::kBump;
  config.bump_penalty = -0.7;
  Env env(config);
  env.reset();
  auto out = env.step(kUp);
  CHECK(out.reward == Approx(-0.7));
  CHECK_FALSE(out.terminated);
  CHECK(env.world().robot() == Position{1, 1});
  CHECK(env.stats().collisions == 1);
  CHECK(env.stats().wasted_moves == 0);
  CHECK(env.step(kRight).reward == Approx(-0.2));  // and it moves on afterwards
}

TEST_CASE("reaching max_steps truncates the episode", "[world][reward]") {
  Config config = text_map_config(kCorridor);
  config.max_steps = 3;
  Env env(config);
  env.reset();
  CHECK_FALSE(env.step(kDown).truncated);
  CHECK_FALSE(env.step(kDown).truncated);
  auto out = env.step(kDown);
  CHECK(out.truncated);
  CHECK_FALSE(out.terminated);
  CHECK(env.ended());
}

TEST_CASE("a terminating last step is terminated, not truncated", "[world][reward]") {
  Config config = text_map_config(kCorridor);
  config.max_steps = 1;
  Env env(config);
  env.reset();
  auto out = env.step(kStop);
  CHECK(out.terminated);
  CHECK_FALSE(out.truncated);
}

TEST_CASE("stepping an ended episode or a bad action is an error", "[world]") {
  Env env(text_map_config(kCorridor));
  SECTION("before reset") {
    CHECK_THROWS_AS(env.step(kDown), Error);
  }
  env.reset();
  SECTION("action out of range") {
    try {
      env.step(5);
      FAIL("no error");
    } catch (const Error& e) {
      CHECK(e.kind() == Error::Kind::kInvalidArgument);
    }
    CHECK_THROWS_AS(env.step(-1), Error);
    CHECK(env.stats().steps == 0);  // nothing happened
  }
  SECTION("after the end") {
    env.step(kStop);
    try {
      env.step(kDown);
      FAIL("no error");
    } catch (const Error& e) {
      CHECK(e.kind() == Error::Kind::kFailedPrecondition);
    }
    env.reset();
    CHECK_NOTHROW(env.step(kDown));
  }
}

TEST_CASE("the episode's metrics add up", "[world][info]") {
  Env env(text_map_config(kCorridor));
  env.reset();
  run(env, {kRight, kRight, kRight, kDown, kLeft, kUp});  // clean, dirt, heavy, ., ., visited
  const EpisodeStats& s = env.stats();
  CHECK(s.steps == 6);
  CHECK(s.cleaned == 1);
  CHECK(s.dirt_left == 2);
  CHECK(s.initial_dirt == 3);
  CHECK(s.wasted_moves == 5);
  CHECK(s.heavy_entries == 1);
  CHECK(s.collisions == 0);
  CHECK(s.visited_cells == 6);  // start, (1,2), (1,3), (1,4), (2,4), (2,3)
  CHECK(s.dirt_cleaned() == Approx(1.0 / 3));
  CHECK(s.efficiency() == Approx(1.0 / 6));
  CHECK(s.coverage() == Approx(6.0 / 48));
  CHECK(s.episode_return == Approx(-0.2 + 1 - 1 - 0.2 - 0.2 - 0.3));
}

TEST_CASE("reward bounds cover every event", "[world][reward]") {
  Env env(text_map_config(kCorridor));
  CHECK(env.reward_max() == Approx(1.0));
  CHECK(env.reward_min() == Approx(-3.0));  // STOP or a wall with all 3 dirt cells left
}

TEST_CASE("each action moves the robot as docs/world.md's Actions table says", "[world]") {
  // svc.proto's Action generates these; the table is the rule they must follow.
  const char* open_map =
      "########\n"
      "#......#\n"
      "#.R....#\n"
      "#......#\n"
      "#......#\n"
      "#......#\n"
      "#......#\n"
      "########\n";
  const std::pair<int, Position> moves[] = {
      {kUp, {1, 2}}, {kLeft, {2, 1}}, {kRight, {2, 3}}, {kDown, {3, 2}}};
  for (const auto& [action, where] : moves) {
    Env env(text_map_config(open_map));
    env.reset();
    REQUIRE(env.world().robot() == Position{2, 2});
    INFO(kActionNames[static_cast<std::size_t>(action)]);
    CHECK_FALSE(env.step(action).terminated);
    CHECK(env.world().robot() == where);
  }
  CHECK(kActionNames == std::array<std::string_view, 5>{"UP", "LEFT", "RIGHT", "DOWN", "STOP"});
  Env env(text_map_config(open_map));
  env.reset();
  CHECK(env.step(kStop).terminated);
  CHECK(env.world().robot() == Position{2, 2});
}
