// One scale's block counts: the encoding ceil(255 n / s^2), blocks on the lattice anchored at
// (0,0) (also left of and above the map), and crops centred on the robot's block.
#include "svc/sim/block_grid.h"

#include <catch2/catch.hpp>
#include <vector>

using namespace svc::sim;

namespace {

constexpr int kSide = 3, kPlane = kSide * kSide;

std::vector<std::uint8_t> crop(const BlockGrid& grid, int row, int col) {
  std::vector<std::uint8_t> out(kNumKnownKinds * kPlane);
  grid.crop(grid.crop_origin(row, col), out.data());
  return out;
}

int byte(const std::vector<std::uint8_t>& c, Known kind, int y, int x) {
  return c[static_cast<int>(kind) * kPlane + y * kSide + x];
}

}  // namespace

TEST_CASE("blocks count their cells as ceil(255 n / s^2)", "[block_grid]") {
  BlockGrid grid;
  grid.reset(3, 1, 20, 20);
  auto c = crop(grid, 4, 4);  // the robot's block is (1,1): rows and cols 3..5
  for (int i = 0; i < kPlane; ++i) {
    CHECK(byte(c, Known::kUnknown, i / 3, i % 3) == 255);
    CHECK(byte(c, Known::kDirt, i / 3, i % 3) == 0);
  }
  grid.change(3, 5, Known::kUnknown, Known::kDirt);
  c = crop(grid, 4, 4);
  CHECK(byte(c, Known::kDirt, 1, 1) == 29);      // ceil(255 / 9)
  CHECK(byte(c, Known::kUnknown, 1, 1) == 227);  // ceil(255 * 8 / 9)
  for (int r = 3; r <= 5; ++r)
    for (int col = 3; col <= 5; ++col)
      if (!(r == 3 && col == 5)) grid.change(r, col, Known::kUnknown, Known::kWall);
  grid.change(3, 5, Known::kDirt, Known::kVisited);
  c = crop(grid, 4, 4);
  CHECK(byte(c, Known::kWall, 1, 1) == 227);
  CHECK(byte(c, Known::kVisited, 1, 1) == 29);
  CHECK(byte(c, Known::kDirt, 1, 1) == 0);
  CHECK(byte(c, Known::kUnknown, 1, 1) == 0);
}

TEST_CASE("the lattice is the map's, so blocks left of row 0 exist", "[block_grid]") {
  BlockGrid grid;
  grid.reset(3, 1, 9, 9);
  grid.change(-1, -1, Known::kUnknown, Known::kWall);  // block (-1,-1)
  // The robot anywhere in block (0,0) sees block (-1,-1) at the crop's top-left.
  for (int row : {0, 1, 2}) {
    for (int col : {0, 2}) {
      const auto c = crop(grid, row, col);
      CHECK(byte(c, Known::kWall, 0, 0) == 29);
      CHECK(grid.crop_origin(row, col) == grid.crop_origin(0, 0));
    }
  }
  // From block (0,1) it is off the crop.
  const auto c = crop(grid, 0, 3);
  for (int i = 0; i < kPlane; ++i) CHECK(byte(c, Known::kWall, i / 3, i % 3) == 0);
  CHECK(grid.crop_origin(0, 3) != grid.crop_origin(0, 2));
}

TEST_CASE("scale 1 is one-hot", "[block_grid]") {
  BlockGrid grid;
  grid.reset(1, 1, 8, 8);
  grid.change(2, 3, Known::kUnknown, Known::kClean);
  grid.change(2, 3, Known::kClean, Known::kVisited);
  const auto c = crop(grid, 2, 2);
  CHECK(byte(c, Known::kVisited, 1, 2) == 255);
  CHECK(byte(c, Known::kClean, 1, 2) == 0);
  CHECK(byte(c, Known::kUnknown, 1, 2) == 0);
  CHECK(byte(c, Known::kUnknown, 1, 1) == 255);
}

TEST_CASE("patching a crop gives the crop taken afresh", "[block_grid]") {
  BlockGrid grid;
  grid.reset(9, 1, 30, 30);
  grid.change(10, 10, Known::kUnknown, Known::kDirt);
  auto patched = crop(grid, 12, 12);
  const BlockGrid::Origin origin = grid.crop_origin(12, 12);
  // The robot's block is (1,1): two cells inside the crop (blocks (1,1) and (0,2)), two
  // outside it (blocks (-1,-1) and (3,0)).
  const int cells[][2] = {{11, 11}, {0, 26}, {-1, -1}, {27, 5}};
  for (const auto& cell : cells) {
    grid.change(cell[0], cell[1], Known::kUnknown, Known::kClean);
    grid.patch(origin, cell[0], cell[1], Known::kUnknown, Known::kClean, patched.data());
  }
  grid.change(10, 10, Known::kDirt, Known::kVisited);
  grid.patch(origin, 10, 10, Known::kDirt, Known::kVisited, patched.data());
  CHECK(patched == crop(grid, 12, 12));
  CHECK(byte(patched, Known::kClean, 0, 2) == 4);  // ceil(255 * 1 / 81)
  CHECK(byte(patched, Known::kClean, 1, 1) == 4);
  CHECK(byte(patched, Known::kVisited, 1, 1) == 4);
}
