// The memory observation (ObservationMode::kMemory): the robot's explored map around it at
// `memory_levels` scales, and two summaries that tell when the task is done.
//
// uint8[6 L + 2][K][K], K = 2 view_radius + 1. Level l (scale s = 3^l) is 6 planes, one per
// Known kind (UNKNOWN, WALL, HEAVY_DIRT, DIRT, CLEAN, VISITED), of the K x K blocks of s x s
// cells (lattice anchored at map cell (0,0)) centred on the block holding the robot; a byte is
// ceil(255 n / s^2), n the block's cells of that kind. Level 0 is the window, one-hot 0/255.
// Plane 6 L is min(255, reachable known dirt) everywhere, plane 6 L + 1 min(255, frontier).
// With memory_compass, ten constant planes follow, five per target of compass.h (dirt, then
// frontier): 255 or 0 for each move UP LEFT RIGHT DOWN that starts a shortest known path to
// the nearest such target, then min(255, its distance in moves), 0 when there is none.
// Everything is kept incrementally, so a step costs the few cells it changes plus the crops.
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include "svc/sim/block_grid.h"
#include "svc/sim/compass.h"
#include "svc/sim/config.h"
#include "svc/sim/explored_map.h"
#include "svc/sim/world.h"

namespace svc::sim {

class MemoryObservation {
 public:
  explicit MemoryObservation(const Config& config);

  // Starts the episode's map and writes the whole observation (observation_size() bytes).
  void reset(const World& world, std::uint8_t* obs);
  // After a step: updates the map and rewrites what changed. `obs` must hold this object's
  // previous observation (the Env's own buffer does).
  void push(const World& world, std::uint8_t* obs);

  const ExploredMap& explored() const { return explored_; }
  static constexpr int kCompassPlanes = 5 * Compass::kNumTargets;

  std::size_t heap_bytes() const;  // as World's

 private:
  void apply_changes();
  void write(const World& world, std::uint8_t* obs, bool everything);

  int radius_, side_;
  std::size_t level_size_;  // kNumKnownKinds * side^2 bytes
  ExploredMap explored_;
  bool with_compass_;
  Compass compass_;
  std::vector<BlockGrid> levels_;
  // This step's changes of the explored map, in map coordinates.
  struct CellChange {
    int row, col;
    Known before, after;
  };
  std::vector<CellChange> changes_;
  // What the buffer holds: each level's crop origin and the two summaries' values.
  std::vector<BlockGrid::Origin> written_origin_;
  std::uint8_t written_dirt_ = 0, written_frontier_ = 0;
  std::array<Compass::Bearing, Compass::kNumTargets> written_bearings_{};
};

}  // namespace svc::sim
