#include "svc/sim/compass.h"

#include <limits>

namespace svc::sim {

void Compass::update(const ExploredMap& map) {
  bearings_ = {};
  bool want[kNumTargets] = {map.reachable_dirt() > 0, map.frontier() > 0};
  // Around heavy dirt if possible (entering it costs), through it if that is the only way.
  search(map, want, false);
  search(map, want, true);
}

void Compass::search(const ExploredMap& map, bool want[kNumTargets], bool through_heavy) {
  if (!want[kDirt] && !want[kFrontier]) return;

  const std::span<const Known> kinds = map.padded_kinds();
  if (stamp_.size() != kinds.size() || search_ == std::numeric_limits<std::uint32_t>::max()) {
    stamp_.assign(kinds.size(), 0);
    distance_.assign(kinds.size(), 0);
    first_moves_.assign(kinds.size(), 0);
    search_ = 0;
  }
  const std::uint32_t search = ++search_;
  const std::ptrdiff_t stride = map.stride();
  const std::array<std::ptrdiff_t, 4> offset = {-stride, -1, 1, stride};  // UP LEFT RIGHT DOWN

  const std::size_t start = map.robot_index();
  stamp_[start] = search;
  distance_[start] = 0;
  queue_.assign(1, static_cast<std::uint32_t>(start));
  // Level by level: a cell's first moves are complete once the level before it is done, and
  // a target's bearing is the union over all its shortest paths.
  std::size_t level_begin = 0;
  for (std::uint32_t distance = 1; level_begin < queue_.size(); ++distance) {
    const std::size_t level_end = queue_.size();
    std::uint8_t found[kNumTargets] = {0, 0};
    for (std::size_t q = level_begin; q < level_end; ++q) {
      const std::size_t i = queue_[q];
      for (int m = 0; m < 4; ++m) {
        const std::size_t n = static_cast<std::size_t>(static_cast<std::ptrdiff_t>(i) + offset[m]);
        const std::uint8_t moves = i == start ? std::uint8_t(1u << m) : first_moves_[i];
        const Known kind = kinds[n];
        if (kind == Known::kUnknown) {
          found[kFrontier] |= moves;
          continue;
        }
        if (kind == Known::kWall || (kind == Known::kHeavyDirt && !through_heavy)) continue;
        if (stamp_[n] != search) {
          stamp_[n] = search;
          distance_[n] = distance;
          first_moves_[n] = moves;
          queue_.push_back(static_cast<std::uint32_t>(n));
        } else if (distance_[n] == distance) {
          first_moves_[n] |= moves;  // another shortest way in
        } else {
          continue;
        }
        if (kind == Known::kDirt) found[kDirt] |= moves;
      }
    }
    for (int t = 0; t < kNumTargets; ++t) {
      if (want[t] && found[t]) {
        bearings_[t] = {found[t], distance};
        want[t] = false;
      }
    }
    if (!want[kDirt] && !want[kFrontier]) return;
    level_begin = level_end;
  }
}

}  // namespace svc::sim
