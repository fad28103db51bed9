// The greedy planner against the real simulator, in-process: it cleans every dirt cell it
// can reach without heavy dirt, within a stated multiple of the optimal number of moves, never
// touches a wall, and stops when it is done.
#include "svc/planner/greedy_planner.h"

#include <algorithm>
#include <catch2/catch.hpp>
#include <chrono>
#include <stdexcept>
#include <string>
#include <vector>

#include "planner_test_util.h"
#include "svc/sim/env.h"

using svc::planner::Belief;
using svc::planner::GreedyPlanner;
using svc::planner::GreedyPlannerOptions;
using svc::planner::ObservationEncoding;
using svc::sim::Collision;
using svc::sim::Config;
using svc::sim::Env;
namespace t = svc::planner::testing;

namespace {

// The stated bound (README): on maps small enough for the brute-force optimum, the planner
// needs at most this many times the optimal number of moves to clean all reachable dirt,
// and on average at most kMeanRatioBound times. It sees only its sensor window and plans
// greedily, so it cannot be optimal; these bounds are what it measurably keeps, with room.
constexpr double kWorstRatioBound = 2.0;
constexpr double kMeanRatioBound = 1.15;

struct Run {
  t::EpisodeResult result;
  int reachable = 0;
  int initial_dirt = 0;
};

Run run_on(const Config& config, std::uint64_t seed, GreedyPlannerOptions options = {}) {
  Env env(config, seed);
  env.reset();
  Run run;
  run.reachable = t::count_reachable_dirt(env.world());
  run.initial_dirt = int(env.stats().initial_dirt);
  GreedyPlanner planner(options);
  run.result = t::run_episode(env, planner, run.reachable);
  return run;
}

// What a planner that does its job must show on any map.
void check_clean_run(const Run& run) {
  const auto& s = run.result.stats;
  CHECK(run.result.dead_reckoning_ok);
  CHECK(s.collisions == 0);
  CHECK(s.heavy_entries == 0);
  CHECK(int(s.cleaned) == run.reachable);
  CHECK(run.result.stopped);
  CHECK_FALSE(run.result.truncated);
}

}  // namespace

TEST_CASE("greedy planner cleans hand-drawn maps and stops", "[planner]") {
  struct Case {
    const char* name;
    const char* map;
    int unreachable_dirt;
  };
  const std::vector<Case> cases = {
      {"open room",
       "##########\n"
       "#R.....d.#\n"
       "#..d.....#\n"
       "#......d.#\n"
       "#.d......#\n"
       "#....d...#\n"
       "#d......d#\n"
       "##########\n",
       0},
      {"heavy dirt in the straight way, a detour exists",
       "############\n"
       "#R..B....dd#\n"
       "#...B..#...#\n"
       "#..........#\n"
       "#####.######\n"
       "#dd.....B..#\n"
       "#d......B..#\n"
       "############\n",
       0},
      {"dirt only behind heavy dirt",
       "##########\n"
       "#R..#dd..#\n"
       "#.d.#dd..#\n"
       "#...B....#\n"
       "#...#....#\n"
       "#.d.#....#\n"
       "#...#..d.#\n"
       "##########\n",
       5},
      {"walled in by heavy dirt",
       "########\n"
       "#......#\n"
       "#.BBB..#\n"
       "#.BRB..#\n"
       "#.BBB..#\n"
       "#..d...#\n"
       "#......#\n"
       "########\n",
       1},
      {"no dirt at all",
       "########\n"
       "#R.....#\n"
       "#..##..#\n"
       "#......#\n"
       "#......#\n"
       "#..#...#\n"
       "#......#\n"
       "########\n",
       0},
      {"a long room: the dirt is out of sight and must be found",
       "########################################\n"
       "#R.....#..............................d#\n"
       "#......#......#########...............d#\n"
       "#.............#.......#...........d....#\n"
       "#......#......#...d...#................#\n"
       "#......#..............#...............d#\n"
       "#......#......#########.....d.........d#\n"
       "########################################\n",
       0},
      {"rooms and doors",
       "################\n"
       "#d....#.......d#\n"
       "#.....#........#\n"
       "#.........B....#\n"
       "#.....#........#\n"
       "###.#######.####\n"
       "#.....#.......d#\n"
       "#..R..#........#\n"
       "#.....B........#\n"
       "#d....#d......d#\n"
       "################\n",
       0},
  };
  for (Collision collision : {Collision::kTerminate, Collision::kBump}) {
    for (const auto& c : cases) {
      INFO(c.name << ", collision " << svc::sim::to_string(collision));
      const Run run = run_on(t::text_map_config(c.map, collision), 1);
      check_clean_run(run);
      CHECK(run.initial_dirt - run.reachable == c.unreachable_dirt);
      CHECK(run.result.last_action == GreedyPlanner::kStop);
    }
  }
}

TEST_CASE("greedy planner is within a stated multiple of the optimum on small maps",
          "[planner][optimum]") {
  struct Shape {
    int h, w;
  };
  // Small rooms the sensor nearly covers, and long ones where it must explore.
  const std::vector<Shape> shapes = {{8, 8}, {9, 11}, {10, 10}, {12, 12}, {8, 20}, {10, 24}};
  double ratio_sum = 0, worst = 0;
  int maps = 0, optimal_runs = 0;
  for (std::uint64_t seed = 1; seed <= 240; ++seed) {
    const Shape shape = shapes[seed % shapes.size()];
    const int dirt = 1 + int(seed % 10);
    const std::string map = t::random_text_map(shape.h, shape.w, dirt, 0.2, 0.05, seed);
    for (Collision collision : {Collision::kTerminate, Collision::kBump}) {
      Env env(t::text_map_config(map, collision), seed);
      env.reset();
      const int reachable = t::count_reachable_dirt(env.world());
      const int optimum = t::optimal_moves(env.world());
      REQUIRE(optimum >= 0);
      GreedyPlanner planner;
      const auto result = t::run_episode(env, planner, reachable);
      INFO("map (seed " << seed << "):\n" << map);
      CHECK(result.dead_reckoning_ok);
      CHECK(result.stats.collisions == 0);
      CHECK(result.stats.heavy_entries == 0);
      CHECK(int(result.stats.cleaned) == reachable);
      CHECK(result.stopped);
      if (reachable == 0) continue;
      const double ratio = double(result.moves_to_clean_all) / optimum;
      CHECK(ratio <= kWorstRatioBound);
      ratio_sum += ratio;
      worst = std::max(worst, ratio);
      optimal_runs += result.moves_to_clean_all == optimum;
      ++maps;
    }
  }
  const double mean = ratio_sum / maps;
  WARN("greedy vs brute-force optimum on " << maps << " maps: mean ratio " << mean << ", worst "
                                           << worst << ", optimal on " << optimal_runs);
  CHECK(mean <= kMeanRatioBound);
}

TEST_CASE("greedy planner cleans all reachable dirt of random paper maps", "[planner][paper]") {
  for (Collision collision : {Collision::kTerminate, Collision::kBump}) {
    for (std::uint64_t seed = 1; seed <= 12; ++seed) {
      Config config;
      config.height = 20;
      config.width = 20;
      config.collision = collision;
      config.max_steps = 2000;
      INFO("20x20 paper map, seed " << seed << ", collision " << svc::sim::to_string(collision));
      check_clean_run(run_on(config, seed));
    }
  }
}

TEST_CASE("greedy planner cleans all reachable dirt of floor plans", "[planner][rooms]") {
  for (std::uint64_t seed = 1; seed <= 6; ++seed) {
    Config config;
    config.height = 40;
    config.width = 60;
    config.generator = svc::sim::Generator::kRooms;
    config.max_steps = 20000;
    INFO("40x60 rooms map, seed " << seed);
    check_clean_run(run_on(config, seed));
  }
}

TEST_CASE("greedy planner reads other sensor sizes, frame counts and the cells mode", "[planner]") {
  struct Variant {
    int radius, frames;
    svc::sim::ObservationMode mode;
  };
  for (const Variant v : {Variant{1, 1, svc::sim::ObservationMode::kGray},
                          Variant{2, 1, svc::sim::ObservationMode::kGray},
                          Variant{3, 3, svc::sim::ObservationMode::kCells},
                          Variant{8, 2, svc::sim::ObservationMode::kCells}}) {
    for (std::uint64_t seed = 1; seed <= 4; ++seed) {
      Config config;
      config.height = 16;
      config.width = 24;
      config.view_radius = v.radius;
      config.frames = v.frames;
      config.observation = v.mode;
      config.max_steps = 3000;
      GreedyPlannerOptions options;
      options.view_radius = v.radius;
      options.encoding = v.mode == svc::sim::ObservationMode::kCells ? ObservationEncoding::kCells
                                                                     : ObservationEncoding::kGray;
      INFO("radius " << v.radius << ", frames " << v.frames << ", seed " << seed);
      check_clean_run(run_on(config, seed, options));
    }
  }
}

TEST_CASE("greedy planner's map is the world it has seen", "[planner]") {
  Config config;
  config.height = 24;
  config.width = 24;
  Env env(config, 7);
  env.reset();
  const auto start = env.world().robot();
  GreedyPlanner planner;
  const auto result = t::run_episode(env, planner, t::count_reachable_dirt(env.world()));
  REQUIRE(result.stopped);
  int known = 0;
  for (int r = 0; r < config.height; ++r) {
    for (int c = 0; c < config.width; ++c) {
      const Belief b = planner.belief(r - start.row, c - start.col);
      if (b == Belief::kUnknown) continue;
      ++known;
      const auto cell = env.world().cell(r, c);
      INFO("cell " << r << ", " << c);
      switch (b) {
        case Belief::kWall:
          CHECK(cell == svc::sim::Cell::kWall);
          break;
        case Belief::kHeavyDirt:
          CHECK(cell == svc::sim::Cell::kHeavyDirt);
          break;
        case Belief::kDirt:
          CHECK(cell == svc::sim::Cell::kDirt);
          break;
        default:
          CHECK((cell == svc::sim::Cell::kClean || cell == svc::sim::Cell::kVisited));
          break;
      }
    }
  }
  CHECK(known > config.height * config.width / 2);
}

TEST_CASE("greedy planner rebuilds its map when an episode starts without reset()", "[planner]") {
  Config config;
  config.height = 20;
  config.width = 20;
  config.max_steps = 2000;
  GreedyPlanner planner;
  for (std::uint64_t seed = 1; seed <= 4; ++seed) {
    Env env(config, seed);
    env.reset();
    const int reachable = t::count_reachable_dirt(env.world());
    // No planner.reset() here, on purpose: the second episode contradicts the first's map.
    while (!env.ended()) env.step(planner.act(env.observation()));
    INFO("seed " << seed);
    CHECK(env.stats().collisions == 0);
    CHECK(int(env.stats().cleaned) == reachable);
  }
  CHECK(planner.relocalisations() >= 3);
}

TEST_CASE("greedy planner rejects observations it cannot read", "[planner]") {
  GreedyPlanner planner;
  std::vector<std::uint8_t> obs(4 * 11 * 11, 255);
  obs[obs.size() - 61] = 76;  // the robot at the newest frame's centre
  CHECK_NOTHROW(planner.act(obs));
  planner.reset();
  CHECK_THROWS_AS(planner.act(std::vector<std::uint8_t>(100, 255)), std::invalid_argument);
  CHECK_THROWS_AS(planner.act(std::vector<std::uint8_t>{}), std::invalid_argument);
  obs[obs.size() - 1] = 77;  // no cell is this grey
  CHECK_THROWS_AS(planner.act(obs), std::invalid_argument);
  GreedyPlannerOptions blind;
  blind.view_radius = 0;
  CHECK_THROWS_AS(GreedyPlanner(blind), std::invalid_argument);
}

TEST_CASE("greedy planner is fast on the paper's 100x100 maps", "[planner][speed]") {
  Config config;  // the defaults: 100 x 100 paper map, 20000 steps
  std::uint64_t steps = 0, plans = 0, cleaned = 0, reachable = 0;
  const auto t0 = std::chrono::steady_clock::now();
  for (std::uint64_t seed = 1; seed <= 3; ++seed) {
    Env env(config, seed);
    env.reset();
    GreedyPlanner planner;
    const int dirt = t::count_reachable_dirt(env.world());
    const auto result = t::run_episode(env, planner, dirt);
    CHECK(result.stats.collisions == 0);
    CHECK(int(result.stats.cleaned) == dirt);
    CHECK(result.stopped);
    cleaned += result.stats.cleaned;
    reachable += std::uint64_t(dirt);
    steps += result.stats.steps;
    plans += planner.plans();
  }
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  WARN("greedy planner on 3 paper maps 100x100: "
       << cleaned << " of " << reachable << " reachable dirt cells cleaned in " << steps
       << " steps, " << plans << " searches, " << seconds << " s");
  // Generous: 100 such episodes must fit in the comparison's budget even under sanitizers.
  CHECK(seconds < 15.0);
}
