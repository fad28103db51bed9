// The cell kinds as svc.proto defines them: the colours of docs/world.md (Grid and cells), grey
// levels that are their BT.601 luma (as the paper turns its camera view to grey), numbers in order.
#include "svc/sim/cell.h"

#include <catch2/catch.hpp>
#include <cmath>
#include <set>
#include <string>

using namespace svc::sim;

TEST_CASE("every cell kind's grey level is the BT.601 luma of its colour", "[cell]") {
  for (int k = 0; k < kNumCellKinds; ++k) {
    const Rgb c = kCellRgb[k];
    const long luma = std::lround(0.299 * c.r + 0.587 * c.g + 0.114 * c.b);
    INFO(std::string(kCellNames[k]));
    CHECK(kCellGray[k] == luma);
  }
}

TEST_CASE("the cell kinds are the world's, numbered as the protocol numbers them", "[cell]") {
  REQUIRE(kNumCellKinds == 6);
  CHECK(cell_rgb(Cell::kWall) == Rgb{0, 0, 0});
  CHECK(cell_rgb(Cell::kHeavyDirt) == Rgb{0, 0, 255});
  CHECK(cell_rgb(Cell::kDirt) == Rgb{0, 255, 0});
  CHECK(cell_rgb(Cell::kClean) == Rgb{255, 255, 255});
  CHECK(cell_rgb(Cell::kVisited) == Rgb{255, 255, 0});
  CHECK(cell_rgb(Cell::kRobot) == Rgb{255, 0, 0});
  CHECK(static_cast<int>(Cell::kRobot) == 5);
  CHECK(cell_name(Cell::kHeavyDirt) == "HEAVY_DIRT");
  std::set<std::string> names(kCellNames.begin(), kCellNames.end());
  CHECK(names.size() == std::size_t(kNumCellKinds));
}
