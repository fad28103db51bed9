// The sensor window at corners and borders, the frame stack's order, and the three
// observation modes, checked against a slow cell-by-cell reading of the world.
#include "svc/sim/sensor.h"

#include <catch2/catch.hpp>
#include <vector>

#include "sim_test_util.h"

using namespace svc::sim;
using namespace svc::sim::test;

namespace {

const char* kMap =
    "########\n"
    "#R.d..B#\n"
    "#.#....#\n"
    "#..d...#\n"
    "#......#\n"
    "#....d.#\n"
    "#......#\n"
    "########\n";

// What the sensor should see, one cell at a time.
std::vector<std::uint8_t> expected_gray_window(const Config& config, const World& world) {
  const int r = config.view_radius, side = config.view_side();
  std::vector<std::uint8_t> out(side * side);
  const Position p = world.robot();
  for (int y = 0; y < side; ++y)
    for (int x = 0; x < side; ++x)
      out[y * side + x] = cell_gray(world.cell(p.row + y - r, p.col + x - r));
  out[r * side + r] = cell_gray(Cell::kRobot);
  return out;
}

std::vector<std::uint8_t> frame(const Env& env, int f) {
  const std::size_t size = env.config().view_side() * env.config().view_side();
  auto obs = env.observation();
  return {obs.begin() + f * size, obs.begin() + (f + 1) * size};
}

}  // namespace

TEST_CASE("outside the map reads as wall at a corner", "[sensor]") {
  Env env(text_map_config(kMap));
  env.reset();
  const auto f = frame(env, 3);
  REQUIRE(f.size() == 121);
  // The robot is at (1,1): the window's rows 0..3 and columns 0..3 lie outside the map.
  for (int y = 0; y < 4; ++y)
    for (int x = 0; x < 11; ++x) CHECK(int(f[y * 11 + x]) == 0);
  for (int y = 0; y < 11; ++y)
    for (int x = 0; x < 4; ++x) CHECK(int(f[y * 11 + x]) == 0);
  CHECK(int(f[5 * 11 + 5]) == 76);   // the robot, red in grey
  CHECK(int(f[5 * 11 + 6]) == 255);  // (1,2) clean
  CHECK(int(f[5 * 11 + 7]) == 150);  // (1,3) dirt
  CHECK(int(f[5 * 11 + 10]) == 29);  // (1,6) heavy dirt
  CHECK(int(f[6 * 11 + 6]) == 0);    // (2,2) wall
  CHECK(int(f[4 * 11 + 5]) == 0);    // (0,1) the border wall
  CHECK(f == expected_gray_window(env.config(), env.world()));
}

TEST_CASE("the window matches the world everywhere along a walk", "[sensor]") {
  Config config;
  config.height = 20;
  config.width = 13;
  config.collision = Collision::kBump;
  Env env(config, 3);
  env.reset();
  Random rng(5);
  for (int i = 0; i < 400; ++i) {
    env.step(static_cast<int>(rng.below(4)));
    REQUIRE(frame(env, 3) == expected_gray_window(env.config(), env.world()));
  }
}

TEST_CASE("at reset all frames are the first view, then they shift oldest first", "[sensor]") {
  Env env(text_map_config(kMap));
  env.reset();
  const auto first = frame(env, 0);
  for (int f = 1; f < 4; ++f) CHECK(frame(env, f) == first);

  env.step(kRight);
  const auto second = frame(env, 3);
  CHECK(second != first);
  CHECK(frame(env, 0) == first);
  CHECK(frame(env, 2) == first);

  env.step(kRight);
  const auto third = frame(env, 3);
  CHECK(frame(env, 1) == first);
  CHECK(frame(env, 2) == second);
  env.step(kDown);
  env.step(kDown);
  CHECK(frame(env, 0) == second);
  CHECK(frame(env, 1) == third);
}

TEST_CASE("the cells mode gives cell kinds, the robot at the centre", "[sensor]") {
  Config config = text_map_config(kMap);
  config.observation = ObservationMode::kCells;
  config.frames = 2;
  config.view_radius = 2;
  Env env(config);
  env.reset();
  auto obs = env.observation();
  REQUIRE(obs.size() == 2 * 5 * 5);
  const std::uint8_t* f = obs.data() + 25;
  CHECK(int(f[2 * 5 + 2]) == int(Cell::kRobot));
  CHECK(int(f[2 * 5 + 3]) == int(Cell::kClean));
  CHECK(int(f[2 * 5 + 4]) == int(Cell::kDirt));
  CHECK(int(f[3 * 5 + 3]) == int(Cell::kWall));
  CHECK(int(f[0]) == int(Cell::kWall));  // outside
  env.step(kRight);
  CHECK(int(env.observation()[25 + 2 * 5 + 1]) == int(Cell::kVisited));  // where it came from
}

TEST_CASE("the rgb mode gives one frame of the world's colours", "[sensor]") {
  Config config = text_map_config(kMap);
  config.observation = ObservationMode::kRgb;
  Env env(config);
  env.reset();
  auto obs = env.observation();
  REQUIRE(obs.size() == 11 * 11 * 3);
  auto px = [&](int y, int x) {
    const std::uint8_t* p = obs.data() + (y * 11 + x) * 3;
    return Rgb{p[0], p[1], p[2]};
  };
  CHECK(px(5, 5) == Rgb{255, 0, 0});
  CHECK(px(5, 6) == Rgb{255, 255, 255});
  CHECK(px(5, 7) == Rgb{0, 255, 0});
  CHECK(px(5, 10) == Rgb{0, 0, 255});
  CHECK(px(0, 0) == Rgb{0, 0, 0});
  env.step(kRight);
  CHECK(px(5, 4) == Rgb{255, 255, 0});  // the start, visited, now left of the robot
}
