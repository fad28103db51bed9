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
  RebuiltMemory(int height, int width, int radius, int levels, bool compass = false)
      : height_(height),
        width_(width),
        radius_(radius),
        levels_(levels),
        compass_(compass),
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
      for (Position n : neighbours(p)) {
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

  // Moves from every known passable cell to the nearest target, by a breadth-first search
  // backwards from all targets at once: known DIRT cells (0 moves away from themselves) or
  // UNKNOWN cells (the frontier; a path into one ends there). -1: none reachable.
  std::vector<int> distances_to(Known target, bool through_heavy) const {
    std::vector<int> d(kinds_.size(), -1);
    std::deque<Position> queue;
    for (int row = -radius_; row < height_ + radius_; ++row)
      for (int col = -radius_; col < width_ + radius_; ++col)
        if (at(row, col) == target) {
          d[index(row, col)] = 0;
          queue.push_back({row, col});
        }
    while (!queue.empty()) {
      const Position p = queue.front();
      queue.pop_front();
      for (Position n : neighbours(p)) {
        const Known k = at(n.row, n.col);
        if (k == Known::kUnknown || k == Known::kWall || d[index(n.row, n.col)] >= 0) continue;
        if (k == Known::kHeavyDirt && !through_heavy) continue;
        d[index(n.row, n.col)] = d[index(p.row, p.col)] + 1;
        queue.push_back(n);
      }
    }
    return d;
  }

  // The compass's five planes for one target: for UP LEFT RIGHT DOWN 255 when the neighbour
  // is passable and one move nearer, then the robot's distance (saturated), 0 for none.
  // Paths avoid heavy dirt unless there is no other.
  std::array<std::uint8_t, 5> bearing(Position robot, Known target) const {
    std::array<std::uint8_t, 5> out{};
    std::vector<int> d = distances_to(target, false);
    bool through_heavy = false;
    if (d[index(robot.row, robot.col)] <= 0) {
      d = distances_to(target, true);
      through_heavy = true;
    }
    const int here = d[index(robot.row, robot.col)];
    if (here <= 0) return out;
    const Position moves[4] = {{robot.row - 1, robot.col},
                               {robot.row, robot.col - 1},
                               {robot.row, robot.col + 1},
                               {robot.row + 1, robot.col}};
    for (int a = 0; a < 4; ++a) {
      const Known k = at(moves[a].row, moves[a].col);
      if (k != Known::kUnknown && k != Known::kWall && (through_heavy || k != Known::kHeavyDirt) &&
          d[index(moves[a].row, moves[a].col)] == here - 1)
        out[a] = 255;
    }
    out[4] = static_cast<std::uint8_t>(std::min(here, 255));
    return out;
  }

  // The whole observation, uint8[6 L + 2 (+ 10)][K][K], for the robot at `robot`.
  std::vector<std::uint8_t> observation(Position robot) const {
    const int side = 2 * radius_ + 1;
    const std::size_t plane = std::size_t(side) * side;
    std::vector<std::uint8_t> out(plane * (6 * levels_ + 2 + (compass_ ? 10 : 0)), 0);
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
    if (compass_) {
      std::size_t p = 6 * levels_ + 2;
      for (Known target : {Known::kDirt, Known::kUnknown}) {
        for (std::uint8_t byte : bearing(robot, target)) {
          std::fill_n(out.begin() + std::ptrdiff_t(p * plane), plane, byte);
          ++p;
        }
      }
    }
    return out;
  }

  static std::array<Position, 4> neighbours(Position p) {
    return {Position{p.row - 1, p.col}, Position{p.row + 1, p.col}, Position{p.row, p.col - 1},
            Position{p.row, p.col + 1}};
  }

  static int floor_div(int a, int b) { return a >= 0 ? a / b : -((-a + b - 1) / b); }

 private:
  std::size_t index(int row, int col) const {
    return std::size_t(row + radius_) * (width_ + 2 * radius_) + col + radius_;
  }
  Known& at_mut(int row, int col) { return kinds_[index(row, col)]; }

  int height_, width_, radius_, levels_;
  bool compass_;
  std::vector<Known> kinds_;
};

}  // namespace svc::sim::test
