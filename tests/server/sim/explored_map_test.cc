// The explored map's reachable dirt and frontier on a small map, worked out by hand, step by
// step; and what it holds outside the map.
#include "svc/sim/explored_map.h"

#include <catch2/catch.hpp>

#include "memory_reference.h"
#include "sim_test_util.h"

using namespace svc::sim;
using namespace svc::sim::test;

namespace {

Env memory_env(int radius) {
  Config config = text_map_config(kCorridorMap);
  config.observation = ObservationMode::kMemory;
  config.view_radius = radius;
  return Env(config);
}

}  // namespace

TEST_CASE("reachable dirt and frontier follow the robot's discoveries", "[explored]") {
  Config config = text_map_config(kCorridorMap);
  config.observation = ObservationMode::kMemory;
  config.view_radius = 1;
  config.collision = Collision::kBump;
  Env env(config);
  env.reset();
  const ExploredMap& map = *env.explored();
  // Robot (1,1) sees rows 0..2, cols 0..2: (1,2) and (2,1) are free, no dirt yet;
  // (1,3) and (3,1) are unknown cells next to them.
  CHECK(map.reachable_dirt() == 0);
  CHECK(map.frontier() == 2);
  CHECK(map.at(1, 3) == Known::kUnknown);
  CHECK(map.at(2, 2) == Known::kWall);
  CHECK(map.reachable(2, 1));

  env.step(kRight);  // (1,2): sees (1,3) and (2,3), both dirt, reachable through (1,3)
  CHECK(map.at(1, 3) == Known::kDirt);
  CHECK(map.reachable_dirt() == 2);
  CHECK(map.frontier() == 4);  // (3,1), (1,4), (2,4), (3,3)

  env.step(kRight);  // (1,3) is cleaned; (1,4) and (2,4) turn out to be wall
  CHECK(map.at(1, 3) == Known::kVisited);
  CHECK(map.reachable_dirt() == 1);
  CHECK(map.frontier() == 2);  // (3,1), (3,3)

  env.step(kRight);  // a bump: nothing new
  CHECK(map.reachable_dirt() == 1);
  CHECK(map.frontier() == 2);

  env.step(kDown);  // (2,3) cleaned; row 3 seen: (3,2) and (3,3) free, (3,4) wall
  CHECK(map.reachable_dirt() == 0);
  CHECK(map.reachable(3, 2));
  CHECK(map.frontier() == 3);  // (3,1), (4,2), (4,3)

  env.step(kLeft);             // a bump into (2,2)
  env.step(kDown);             // (3,3): sees (4,2) wall, (4,3) free, (4,4) wall
  CHECK(map.frontier() == 2);  // (3,1), (5,3)
  env.step(kLeft);             // (3,2): sees (3,1), dirt at last, and (4,1) wall
  CHECK(map.at(3, 1) == Known::kDirt);
  CHECK(map.reachable_dirt() == 1);
  CHECK(map.frontier() == 2);  // (5,3), and the border cell (3,0), never in a window yet
  CHECK(map.at(3, 0) == Known::kUnknown);
}

TEST_CASE("outside the map, seen cells are wall and the rest unknown", "[explored]") {
  Env env = memory_env(2);
  env.reset();
  const ExploredMap& map = *env.explored();
  // Robot (1,1), radius 2: the window reaches rows and columns -1..3.
  CHECK(map.at(-1, -1) == Known::kWall);
  CHECK(map.at(-1, 3) == Known::kWall);
  CHECK(map.at(-2, 0) == Known::kUnknown);  // beyond any window
  CHECK(map.at(0, 4) == Known::kUnknown);   // inside the map, not yet seen
  CHECK(map.at(1, 1) == Known::kVisited);
  CHECK_FALSE(map.reachable(-1, -1));
}
