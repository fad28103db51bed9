// The greedy planner: the classical baseline a roboticist would try first.
//
// It sees only what every agent sees, the sensor window of the observation, and keeps its own
// map of what it has seen, in cells relative to where it started (dead reckoning: it knows its
// own moves). It goes by breadth-first search to the nearest known dirt cell, never through a
// wall or heavy dirt; with no reachable dirt known it goes to the nearest frontier (a known
// free cell next to an unseen one); with neither it answers STOP.
//
// Pure: no sockets, no simulator, no randomness. The caller feeds it each observation and
// executes the action it returns; a new episode starts with reset().
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "svc/v1/vocabulary.h"

namespace svc::planner {

#define SVC_PLANNER_ACTION(constant, name, number, row, col) constant = number,

// How an observation encodes a cell (the `gray` and `cells` observation modes of
// docs/world.md, The sensor window).
enum class ObservationEncoding { kGray, kCells };

struct GreedyPlannerOptions {
  int view_radius = 5;  // the sensor sees (2r+1)^2 cells; at least 1
  ObservationEncoding encoding = ObservationEncoding::kGray;
  // Among dirt cells at the same shortest distance, take first the one with the fewest dirt
  // neighbours: a cell left behind with no dirt around it costs a trip back later.
  bool prefer_isolated_dirt = true;
};

// What the planner believes of one cell of its own map.
enum class Belief : std::uint8_t {
  kUnknown,    // not seen yet
  kWall,       // never entered
  kHeavyDirt,  // never entered: it costs and cannot be cleaned
  kDirt,       // a goal
  kFree,       // clean or visited: passable, nothing to do
};

// A cell of the planner's map: rows down and columns right of its start cell.
struct RelativeCell {
  int row = 0;
  int col = 0;
  friend bool operator==(RelativeCell, RelativeCell) = default;
};

class GreedyPlanner {
 public:
  // The action numbers kUp, kLeft, kRight, kDown, kStop: svc.proto's Action (docs/world.md,
  // Actions).
  enum : int { SVC_V1_ACTIONS(SVC_PLANNER_ACTION) };

  // Throws std::invalid_argument for a view radius below 1.
  explicit GreedyPlanner(GreedyPlannerOptions options = {});

  // Forgets the map: the next observation is the first of a new episode.
  void reset();

  // The action for this observation ([frames][side][side], newest frame last; any number of
  // frames). Assumes the action it returned last was executed. Throws std::invalid_argument
  // for an observation of the wrong size or a byte that encodes no cell.
  int act(std::span<const std::uint8_t> observation);

  // For tests and tools.
  RelativeCell position() const { return {robot_row_, robot_col_}; }
  Belief belief(int row, int col) const;          // Unknown outside what it has seen
  std::uint64_t plans() const { return plans_; }  // searches run since construction
  // Times the observation contradicted the map (e.g. a new episode without reset()), so the
  // map was dropped and rebuilt from the current view.
  std::uint64_t relocalisations() const { return relocalisations_; }
  // Moves it expected to end in a wall (collision: bump); 0 unless the map was wrong.
  std::uint64_t bumps() const { return bumps_; }

 private:
  enum class Goal { kNone, kDirt, kFrontier };

  void clear_map();
  void ensure_window_inside();
  std::size_t index(int row, int col) const {
    return std::size_t(row + origin_row_) * std::size_t(cols_) + std::size_t(col + origin_col_);
  }
  Belief decode(std::uint8_t byte, int row, int col) const;
  bool contradicts_map(const std::uint8_t* frame) const;
  void ingest(const std::uint8_t* frame);
  bool is_frontier(std::size_t i) const;
  bool goal_still_valid() const;
  void plan();

  GreedyPlannerOptions options_;
  int side_;

  // The map: rows_ x cols_ cells; relative cell (0, 0) is at (origin_row_, origin_col_). It
  // grows as the robot sees more, always with a margin of unknown cells around what is known,
  // so the search never needs a bounds check.
  int rows_ = 0, cols_ = 0, origin_row_ = 0, origin_col_ = 0;
  std::vector<Belief> map_;
  int dirt_known_ = 0;

  bool started_ = false;
  int robot_row_ = 0, robot_col_ = 0;
  int last_action_ = kStop;

  // The plan: actions still to take, and where they lead. Kept across steps until it is
  // done or something seen makes it worse than a new search could be.
  std::vector<std::uint8_t> path_;  // reversed: the next action is path_.back()
  Goal goal_ = Goal::kNone;
  RelativeCell goal_cell_;
  bool new_dirt_seen_ = false;

  // Search scratch, reused: a cell is visited in this search when stamp_[i] == search_stamp_.
  std::vector<std::uint32_t> stamp_;
  std::vector<std::uint8_t> came_by_;
  std::vector<std::uint32_t> queue_;
  std::uint32_t search_stamp_ = 0;

  std::uint64_t plans_ = 0, relocalisations_ = 0, bumps_ = 0;
};

#undef SVC_PLANNER_ACTION

}  // namespace svc::planner
