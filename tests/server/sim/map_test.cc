// The paper generator's proportions over many seeds.
#include "svc/sim/map.h"

#include <catch2/catch.hpp>

using namespace svc::sim;

TEST_CASE("paper maps have the original's proportions", "[map][paper]") {
  Config config;  // 100 x 100
  long counts[kNumCellKinds] = {};
  long interior = 0;
  for (std::uint64_t seed = 0; seed < 50; ++seed) {
    Random rng(seed);
    const Map map = generate_paper(config, rng);
    for (int r = 1; r < map.height - 1; ++r)
      for (int c = 1; c < map.width - 1; ++c) ++counts[int(map.at(r, c))], ++interior;
    for (int c = 0; c < map.width; ++c) {
      REQUIRE(map.at(0, c) == Cell::kWall);
      REQUIRE(map.at(map.height - 1, c) == Cell::kWall);
    }
  }
  // Phi(-1) = 0.1587, 1 - Phi(2) = 0.0228, Phi(2) - Phi(1) = 0.1359, the rest 0.6827.
  // 480,200 cells: one standard deviation of a share is below 0.0007, so 0.003 is > 4 sigma.
  const double n = double(interior);
  CHECK(counts[int(Cell::kWall)] / n == Approx(0.1587).margin(0.003));
  CHECK(counts[int(Cell::kHeavyDirt)] / n == Approx(0.0228).margin(0.003));
  CHECK(counts[int(Cell::kClean)] / n == Approx(0.1359).margin(0.003));
  CHECK(counts[int(Cell::kDirt)] / n == Approx(0.6827).margin(0.003));
  CHECK(counts[int(Cell::kVisited)] == 0);
}

TEST_CASE("paper thresholds are configuration", "[map][paper]") {
  Config config;
  config.paper_wall_below = 0.0;  // half the cells
  Random rng(1);
  const Map map = generate_paper(config, rng);
  const double walls = map.count(Cell::kWall) - (2 * 100 + 2 * 98);
  CHECK(walls / (98 * 98) == Approx(0.5).margin(0.03));
}

TEST_CASE("the same seed gives the same map, another seed another", "[map]") {
  Config config;
  for (Generator g : {Generator::kPaper, Generator::kRooms}) {
    config.generator = g;
    Random a(42), b(42), c(43);
    const Map ma = generate_map(config, a), mb = generate_map(config, b),
              mc = generate_map(config, c);
    CHECK(ma.cells == mb.cells);
    CHECK(ma.cells != mc.cells);
  }
}
