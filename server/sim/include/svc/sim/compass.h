// The way to what is left, as the robot knows it: which of the four moves start a shortest
// path, over known passable cells, to the nearest reachable known dirt and to the nearest
// frontier cell (an unknown cell next to a reachable one), and how far each is. The explored
// map's two counts say that something is left; the compass says where, so a policy can walk
// to dirt it saw a thousand steps ago without keeping the map in its own weights.
//
// Paths keep off heavy dirt (entering it costs as much as a dirt cell earns) and go through
// it only when a target can be reached no other way: known cells that are not wall, as
// ExploredMap counts them reachable. Distances are in moves; a path to a frontier cell ends
// with the move into it, which the robot will have seen before it gets there (an unknown cell
// is always outside the window).
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include "svc/sim/explored_map.h"

namespace svc::sim {

class Compass {
 public:
  enum Target { kDirt = 0, kFrontier = 1 };
  static constexpr int kNumTargets = 2;

  struct Bearing {
    std::uint8_t moves = 0;      // bit a: action a (0..3) starts a shortest path
    std::uint32_t distance = 0;  // moves to the nearest target; 0 when there is none
  };

  // Searches breadth first from the robot, stopping as soon as both nearest targets are
  // known (or proved absent: the map's counts say when there is none to find).
  void update(const ExploredMap& map);
  const Bearing& bearing(Target t) const { return bearings_[t]; }

 private:
  // One breadth-first search for the targets still wanted; found ones are no longer wanted.
  void search(const ExploredMap& map, bool want[kNumTargets], bool through_heavy);

  std::array<Bearing, kNumTargets> bearings_{};
  // Per padded cell: the search that reached it (to avoid clearing), at what distance, and
  // the first moves of the shortest paths to it.
  std::vector<std::uint32_t> stamp_, distance_;
  std::vector<std::uint8_t> first_moves_;
  std::vector<std::uint32_t> queue_;
  std::uint32_t search_ = 0;
};

}  // namespace svc::sim
