// The paper's measure of a good cleaner: what every step's info and every episode's summary
// carries (docs/world.md, Infos and metrics).
#pragma once

#include <cstdint>

namespace svc::sim {

struct EpisodeStats {
  std::uint32_t cleaned = 0;        // dirt cells cleaned
  std::uint32_t dirt_left = 0;      // dirt cells still dirty
  std::uint32_t initial_dirt = 0;   // dirt cells at reset
  std::uint32_t steps = 0;          // steps taken
  std::uint32_t wasted_moves = 0;   // steps onto CLEAN, VISITED or HEAVY_DIRT
  std::uint32_t heavy_entries = 0;  // steps onto HEAVY_DIRT
  std::uint32_t collisions = 0;     // moves into a wall
  std::uint32_t visited_cells = 0;  // distinct non-wall cells the robot has been on
  std::uint32_t free_cells = 0;     // non-wall cells of the map
  double episode_return = 0.0;      // sum of rewards (the metric "return")

  // cleaned / initial_dirt; 0 for a map without dirt.
  double dirt_cleaned() const { return initial_dirt ? double(cleaned) / initial_dirt : 0.0; }
  // cleaned / steps; 0 before the first step. At most 1: a step cleans at most one cell.
  double efficiency() const { return steps ? double(cleaned) / steps : 0.0; }
  // distinct non-wall cells visited / non-wall cells.
  double coverage() const { return free_cells ? double(visited_cells) / free_cells : 0.0; }

  friend bool operator==(const EpisodeStats&, const EpisodeStats&) = default;
};

}  // namespace svc::sim
