// The compass (kept as distance fields) gives after every step exactly the planes of a
// search from scratch: breadth first backwards from every target over the robot's explored
// map, around heavy dirt unless no target can be reached so. Long walks of many episodes on
// paper and rooms maps 8x8 to 100x100, radii 1 to 5, walls that bump or end the episode,
// STOP; and by hand, a way through heavy dirt taken only while there is no other.
#include "svc/sim/compass.h"

#include <array>
#include <catch2/catch.hpp>
#include <string>
#include <vector>

#include "sim_test_util.h"
#include "svc/sim/env.h"
#include "svc/sim/random.h"

using namespace svc::sim;
using namespace svc::sim::test;

namespace {

// The five planes' byte for one target (UP LEFT RIGHT DOWN: 255 or 0, then the distance),
// searched from scratch over `map`'s cells. The map itself is checked against one rebuilt
// from the sensor's windows in memory_observation_test.cc.
std::array<std::uint8_t, 5> searched_bearing(const ExploredMap& map, Known target,
                                             int* through_heavy_found = nullptr) {
  const std::span<const Known> kinds = map.padded_kinds();
  const std::ptrdiff_t w = map.stride();
  const std::ptrdiff_t offset[4] = {-w, -1, 1, w};
  // Kept from call to call: the walks search a 100x100 map tens of thousands of times.
  static std::vector<int> d;
  static std::vector<std::size_t> queue;
  auto search = [&](bool through_heavy) {
    d.assign(kinds.size(), -1);
    queue.clear();
    for (std::size_t i = 0; i < kinds.size(); ++i)
      if (kinds[i] == target) {
        d[i] = 0;
        queue.push_back(i);
      }
    for (std::size_t head = 0; head < queue.size(); ++head) {
      const std::size_t i = queue[head];
      for (std::ptrdiff_t o : offset) {
        const std::ptrdiff_t n = std::ptrdiff_t(i) + o;
        if (n < 0 || n >= std::ptrdiff_t(kinds.size()) || d[n] >= 0) continue;
        const Known k = kinds[n];
        if (k == Known::kUnknown || k == Known::kWall) continue;
        if (k == Known::kHeavyDirt && !through_heavy) continue;
        d[n] = d[i] + 1;
        queue.push_back(std::size_t(n));
      }
    }
  };
  const std::size_t robot = map.robot_index();
  bool through_heavy = false;
  search(false);
  if (d[robot] <= 0) {
    search(true);
    through_heavy = true;
  }
  std::array<std::uint8_t, 5> out{};
  if (d[robot] <= 0) return out;
  if (through_heavy && through_heavy_found) ++*through_heavy_found;
  for (int a = 0; a < 4; ++a) {
    const std::size_t n = robot + offset[a];
    const Known k = kinds[n];
    if (k != Known::kUnknown && k != Known::kWall && (through_heavy || k != Known::kHeavyDirt) &&
        d[n] == d[robot] - 1)
      out[a] = 255;
  }
  out[4] = static_cast<std::uint8_t>(std::min(d[robot], 255));
  return out;
}

// The observation's ten compass planes against the search, every byte; "" when equal.
std::string compass_difference(const Env& env, int* through_heavy_found = nullptr) {
  const Config& c = env.config();
  const std::size_t plane = std::size_t(c.view_side()) * c.view_side();
  const std::uint8_t* planes = env.observation().data() + (6 * c.memory_levels + 2) * plane;
  int p = 0;
  for (Known target : {Known::kDirt, Known::kUnknown}) {
    const std::array<std::uint8_t, 5> want =
        searched_bearing(*env.explored(), target, through_heavy_found);
    for (int k = 0; k < 5; ++k, ++p) {
      for (std::size_t i = 0; i < plane; ++i) {
        if (planes[p * plane + i] != want[k]) {
          return std::string(target == Known::kDirt ? "dirt" : "frontier") + " plane " +
                 std::to_string(k) + ": got " + std::to_string(planes[p * plane + i]) + ", want " +
                 std::to_string(want[k]);
        }
      }
    }
  }
  return "";
}

struct Walk {
  int height, width;
  Generator generator;
  int radius;
  Collision collision;
  int max_steps;         // short episodes: many resets
  int steps;             // in all, over as many episodes as they take
  std::string map = {};  // the file generator's text map
};

// A text map (no start: each episode draws one) thick with heavy dirt, so that the way to
// the nearest target often goes through it, or only round it the long way.
std::string heavy_map(int height, int width, std::uint64_t seed) {
  Random rng(seed);
  std::string map;
  for (int row = 0; row < height; ++row) {
    for (int col = 0; col < width; ++col) {
      const std::uint32_t u = rng.below(100);
      const bool border = row == 0 || col == 0 || row == height - 1 || col == width - 1;
      map += border || u < 12 ? '#' : u < 40 ? 'B' : u < 75 ? 'd' : '.';
    }
    map += '\n';
  }
  return map;
}

// Runs of one direction 1..8 long (walks that get somewhere), now and then a STOP; every
// step checked. Returns the bearings that could only go through heavy dirt.
int check_walks(std::span<const Walk> walks, std::uint64_t seed) {
  int through_heavy = 0;
  for (const Walk& w : walks) {
    Config config = w.map.empty() ? Config{} : text_map_config(w.map);
    if (w.map.empty()) {
      config.height = w.height;
      config.width = w.width;
      config.generator = w.generator;
    }
    config.view_radius = w.radius;
    config.collision = w.collision;
    config.max_steps = w.max_steps;
    config.observation = ObservationMode::kMemory;
    config.memory_levels = 1;
    config.memory_compass = 1;
    INFO(w.height << "x" << w.width << " " << to_string(w.generator) << " radius " << w.radius
                  << " " << to_string(w.collision));
    Env env(config, seed);
    env.reset();
    REQUIRE(compass_difference(env) == "");
    Random rng(seed++ * 13 + 5);
    int direction = 0, left = 0, episodes = 1;
    for (int t = 0; t < w.steps; ++t) {
      int action = direction;
      if (rng.below(400) == 0) {
        action = kStop;
      } else if (left-- <= 0) {
        action = direction = static_cast<int>(rng.below(4));
        left = static_cast<int>(rng.below(8));
      }
      const StepOutcome out = env.step(action);
      INFO("episode " << episodes << ", step " << env.stats().steps);
      REQUIRE(compass_difference(env, &through_heavy) == "");
      if (out.terminated || out.truncated) {
        env.reset();
        ++episodes;
        REQUIRE(compass_difference(env) == "");
      }
    }
    CHECK(episodes > 1);
  }
  return through_heavy;
}

}  // namespace

TEST_CASE("the compass equals a search from scratch over long walks of many episodes",
          "[memory][compass]") {
  const Walk walks[] = {
      {8, 8, Generator::kPaper, 1, Collision::kTerminate, 200, 3000},
      {8, 8, Generator::kRooms, 5, Collision::kBump, 150, 3000},
      {12, 20, Generator::kRooms, 2, Collision::kBump, 400, 4000},
      {16, 16, Generator::kPaper, 3, Collision::kTerminate, 1000, 4000},
      {24, 24, Generator::kRooms, 1, Collision::kBump, 800, 6000},
      {32, 32, Generator::kPaper, 4, Collision::kBump, 1500, 6000},
      {50, 41, Generator::kRooms, 5, Collision::kBump, 2500, 5000},
      {64, 64, Generator::kPaper, 2, Collision::kBump, 3000, 6000},
      {100, 100, Generator::kRooms, 3, Collision::kBump, 2000, 4000},
      {100, 100, Generator::kPaper, 5, Collision::kBump, 2000, 4000},
  };
  check_walks(walks, 300);
}

TEST_CASE("the compass equals a search from scratch on maps thick with heavy dirt",
          "[memory][compass]") {
  const Walk walks[] = {
      {20, 20, Generator::kFile, 2, Collision::kBump, 500, 4000, heavy_map(20, 20, 1)},
      {30, 45, Generator::kFile, 4, Collision::kBump, 1500, 4000, heavy_map(30, 45, 2)},
      {12, 16, Generator::kFile, 1, Collision::kTerminate, 300, 3000, heavy_map(12, 16, 3)},
  };
  // The through-heavy fields are built once an episode needs them and kept from then on:
  // both, many times.
  CHECK(check_walks(walks, 700) > 1000);
}

TEST_CASE("the compass goes through heavy dirt only while there is no way around",
          "[memory][compass]") {
  auto compass = [](const std::string& map) {
    Config config = text_map_config(map);
    config.observation = ObservationMode::kMemory;
    config.memory_levels = 1;
    config.memory_compass = 1;
    config.view_radius = 7;  // the whole map in view from the start
    return config;
  };
  // The dirt's plane p (UP LEFT RIGHT DOWN, distance) at the centre of the window.
  auto dirt = [](const Env& env, int p) { return env.observation()[std::size_t(8 + p) * 225]; };

  // Five moves RIGHT through the heavy dirt, or nine around it by row 3: around.
  Env around(
      compass("########\n"
              "#R.B..d#\n"
              "#.####.#\n"
              "#......#\n"
              "########\n"
              "########\n"
              "########\n"
              "########\n"));
  around.reset();
  CHECK(dirt(around, kDown) == 255);
  CHECK(dirt(around, kRight) == 0);
  CHECK(dirt(around, 4) == 9);
  CHECK(around.observation()[std::size_t(8 + 5 + 4) * 225] == 0);  // nothing left to explore
  CHECK(compass_difference(around) == "");

  // No way around: through it, until the robot stands on it and the rest is clear.
  Env through(
      compass("########\n"
              "#R.B.d##\n"
              "########\n"
              "########\n"
              "########\n"
              "########\n"
              "########\n"
              "########\n"));
  through.reset();
  CHECK(dirt(through, kRight) == 255);
  CHECK(dirt(through, 4) == 4);
  through.step(kRight);
  through.step(kRight);  // onto the heavy dirt, which reads VISITED under the robot
  CHECK(dirt(through, kRight) == 255);
  CHECK(dirt(through, 4) == 2);
  CHECK(compass_difference(through) == "");
  through.step(kLeft);  // off it again: heavy dirt in the way, the only way
  CHECK(dirt(through, kRight) == 255);
  CHECK(dirt(through, kLeft) == 0);
  CHECK(dirt(through, 4) == 3);
  CHECK(compass_difference(through) == "");
}
