// The memory observation rebuilt the slow way, for the tests: an explored map filled in from
// the windows a `cells`-mode sensor showed and where the robot stood, block counts summed
// cell by cell, and the reachable dirt and frontier found by breadth-first search. It shares
// nothing with the library's incremental code but the definition.
#pragma once

#include <array>
#include <cstdint>
#include <deque>
#include <span>
#include <vector>

#include "svc/sim/explored_map.h"
#include "svc/sim/map.h"

namespace svc::sim::test {

// A small map of corridors, dead ends and heavy dirt for the memory tests, worked out by hand
// in explored_map_test.cc.
inline constexpr const char* kCorridorMap =
    "########\n"
    "#R.d#..#\n"
    "#.#d#d.#\n"
    "#d..#..#\n"
    "###.##.#\n"
    "#B.....#\n"
    "#..d...#\n"
    "########\n";

class RebuiltMemory {
 public:
  RebuiltMemory(int height, int width, int radius, int levels)
      : height_(height),
        width_(width),
        radius_(radius),
        levels_(levels),
        kinds_(std::size_t(height + 2 * radius) * (width + 2 * radius), Known::kUnknown) {}

  // One window of the cells observation (frames 1), centred on the robot at `robot`.
  void see(std::span<const std::uint8_t> window, Position robot) {
    const int side = 2 * radius_ + 1;
    for (int y = 0; y < side; ++y) {
      for (int x = 0; x < side; ++x) {
        const std::uint8_t cell = window[std::size_t(y) * side + x];
        // The centre reads ROBOT: the robot's own cell is VISITED.
        const Known kind = (y == radius_ && x == radius_) ? Known::kVisited : known(Cell(cell));
        at_mut(robot.row + y - radius_, robot.col + x - radius_) = kind;
      }
    }
  }

  Known at(int row, int col) const {
    if (row < -radius_ || col < -radius_ || row >= height_ + radius_ || col >= width_ + radius_)
      return Known::kUnknown;
    return kinds_[index(row, col)];
  }

  struct Reach {
    int dirt = 0;      // known DIRT cells reachable from the robot
    int frontier = 0;  // UNKNOWN cells next to a reachable cell
    std::vector<Position> cells;
  };
  // Breadth-first from the robot through known non-wall cells.
  Reach reach(Position robot) const {
    Reach out;
    std::vector<char> seen(kinds_.size(), 0), front(kinds_.size(), 0);
    std::deque<Position> queue{robot};
    seen[index(robot.row, robot.col)] = 1;
    while (!queue.empty()) {
      const Position p = queue.front();
      queue.pop_front();
      out.cells.push_back(p);
      if (at(p.row, p.col) == Known::kDirt) ++out.dirt;
      const Position next[4] = {
          {p.row - 1, p.col}, {p.row + 1, p.col}, {p.row, p.col - 1}, {p.row, p.col + 1}};
      for (Position n : next) {
        const Known k = at(n.row, n.col);
        if (k == Known::kUnknown) {
          char& f = front[index(n.row, n.col)];
          out.frontier += !f;
          f = 1;
        } else if (k != Known::kWall && !seen[index(n.row, n.col)]) {
          seen[index(n.row, n.col)] = 1;
          queue.push_back(n);
        }
      }
    }
    return out;
  }

  // The whole observation, uint8[6 L + 2][K][K], for the robot at `robot`.
  std::vector<std::uint8_t> observation(Position robot) const {
    const int side = 2 * radius_ + 1;
    const std::size_t plane = std::size_t(side) * side;
    std::vector<std::uint8_t> out(plane * (6 * levels_ + 2), 0);
    int s = 1;
    for (int l = 0; l < levels_; ++l, s *= 3) {
      // Block (i, j) holds rows i*s .. i*s+s-1; the crop's top-left block is the robot's
      // block minus the radius.
      const int top = floor_div(robot.row, s) - radius_;
      const int left = floor_div(robot.col, s) - radius_;
      std::vector<std::array<int, kNumKnownKinds>> counts(plane, std::array<int, 6>{});
      // Sum every known cell into its block; the rest of each block is UNKNOWN.
      for (int row = -radius_; row < height_ + radius_; ++row) {
        const int by = floor_div(row, s) - top;
        if (by < 0 || by >= side) continue;
        for (int col = -radius_; col < width_ + radius_; ++col) {
          const int bx = floor_div(col, s) - left;
          if (bx < 0 || bx >= side) continue;
          const Known k = at(row, col);
          if (k != Known::kUnknown) ++counts[by * side + bx][static_cast<int>(k)];
        }
      }
      for (std::size_t b = 0; b < plane; ++b) {
        int known_cells = 0;
        for (int k = 1; k < kNumKnownKinds; ++k) known_cells += counts[b][k];
        counts[b][0] = s * s - known_cells;
        for (int k = 0; k < kNumKnownKinds; ++k) {
          const int n = counts[b][k];
          // ceil(255 n / s^2)
          out[(std::size_t(6 * l + k)) * plane + b] =
              static_cast<std::uint8_t>((255 * n + s * s - 1) / (s * s));
        }
      }
    }
    const Reach r = reach(robot);
    for (std::size_t i = 0; i < plane; ++i) {
      out[6 * levels_ * plane + i] = static_cast<std::uint8_t>(std::min(r.dirt, 255));
      out[(6 * levels_ + 1) * plane + i] = static_cast<std::uint8_t>(std::min(r.frontier, 255));
    }
    return out;
  }

  static int floor_div(int a, int b) { return a >= 0 ? a / b : -((-a + b - 1) / b); }

 private:
  std::size_t index(int row, int col) const {
    return std::size_t(row + radius_) * (width_ + 2 * radius_) + col + radius_;
  }
  Known& at_mut(int row, int col) { return kinds_[index(row, col)]; }

  int height_, width_, radius_, levels_;
  std::vector<Known> kinds_;
};

}  // namespace svc::sim::test
