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
//
// Distance fields (distance_field.h) keep every cell's distance to each target around heavy
// dirt as the map changes: a step costs the few cells whose distances it changes, and the
// bearings are read off the robot's four neighbours. The fields through heavy dirt are read
// only when a target cannot be reached around it, so they are built the first time an
// episode needs one, and from then on catch up with the map only when read.
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include "svc/sim/distance_field.h"
#include "svc/sim/explored_map.h"

namespace svc::sim {

class Compass {
 public:
  enum Target { kDirt = 0, kFrontier = 1 };
  static constexpr int kNumTargets = 2;

  struct Bearing {
    std::uint8_t moves = 0;      // bit a: action a (0..3) starts a shortest path
    std::uint32_t distance = 0;  // moves to the nearest target; 0 when there is none
    bool operator==(const Bearing&) const = default;
  };

  Compass();
  // After `map.reset()`: the fields of its first window (the changes it recorded).
  void reset(const ExploredMap& map);
  // After `map.update()`, before its changes are cleared: each batch of changes exactly once.
  void update(const ExploredMap& map);
  const Bearing& bearing(Target t) const { return bearings_[t]; }

  std::size_t heap_bytes() const;  // as World's

 private:
  // The bearings from the robot's cell, off the fields.
  void aim(const ExploredMap& map);
  // The field through heavy dirt for target t, searched over the whole map.
  void build_through(const ExploredMap& map, int t);

  // Per target: around heavy dirt, and through it (built the first time an episode needs it,
  // then behind the map until read again).
  std::array<DistanceField, kNumTargets> around_, through_;
  std::array<bool, kNumTargets> through_built_{};
  std::vector<ExploredMap::Change> known_;  // build_through()'s
  std::array<Bearing, kNumTargets> bearings_{};
  std::size_t robot_ = 0;  // where the bearings were taken
};

}  // namespace svc::sim
