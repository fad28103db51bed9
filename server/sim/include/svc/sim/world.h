// One episode's world: the grid as it is now, the robot, and the episode's statistics.
// The grid is stored with a border of walls `pad` cells wide, so that the sensor window is
// read by plain row copies and a move is one index addition: no bounds checks on the hot path.
#pragma once

#include <cstdint>
#include <vector>

#include "svc/sim/action.h"
#include "svc/sim/cell.h"
#include "svc/sim/config.h"
#include "svc/sim/episode_stats.h"
#include "svc/sim/map.h"

namespace svc::sim {

// What one step did.
struct StepOutcome {
  double reward = 0.0;
  bool terminated = false;  // a wall (collision: terminate) or STOP ended the episode
  bool truncated = false;   // max_steps reached
};

class World {
 public:
  // `config` must be valid and outlive the world; the padding is the sensor's radius.
  // `start` must be a non-wall cell of `map`.
  World(const Config& config, const Map& map, Position start);

  // Starts over on another map, reusing the storage.
  void reset(const Map& map, Position start);

  // Applies one action; the episode must not have ended. Actions are checked by the caller.
  StepOutcome step(Action action);
  // Asks the memory system for what step(action) and the sensor after it will read: with
  // hundreds of worlds stepped in turn, their grids do not stay in the cache, and a step that
  // waits for its cell costs several times its work. Only a hint: it changes nothing.
  void prefetch(Action action) const;

  int height() const { return height_; }
  int width() const { return width_; }
  Position robot() const;
  Cell cell(int row, int col) const;   // outside the map reads as kWall
  int visits(int row, int col) const;  // times the robot has been on the cell (saturates at 255)
  const EpisodeStats& stats() const { return stats_; }
  bool ended() const { return ended_; }

  // Padded storage, for the sensor: `stride()` cells a row, `pad()` cells of wall around.
  int pad() const { return pad_; }
  int stride() const { return stride_; }
  const Cell* padded_cells() const { return cells_.data(); }
  const std::uint8_t* padded_gray() const { return gray_.data(); }
  std::size_t robot_index() const { return robot_; }

  // The bytes its storage holds on the heap (capacities, not sizes): what a server counts
  // against its memory limit.
  std::size_t heap_bytes() const;

 private:
  void enter(std::size_t index, Cell becomes);

  const Config* config_;
  int height_, width_, pad_, stride_;
  std::vector<Cell> cells_;
  std::vector<std::uint8_t> gray_;
  std::vector<std::uint8_t> visits_;
  std::size_t robot_ = 0;
  EpisodeStats stats_;
  bool ended_ = false;
  int offsets_[kNumActions];
};

}  // namespace svc::sim
