#include "svc/planner/greedy_planner.h"

#include <algorithm>
#include <array>
#include <limits>
#include <stdexcept>
#include <string>

namespace svc::planner {
namespace {

// The moves (the actions but STOP) and each one's row and column offset: svc.proto's Action.
constexpr int kNumMoves = SVC_V1_MOVES;
constexpr int kMoveDRow[] = {SVC_V1_ACTION_ROWS};
constexpr int kMoveDCol[] = {SVC_V1_ACTION_COLS};

// Each cell kind's grey level (BT.601 luma of the paper's colour) and number, taken from
// svc.proto's Cell (docs/world.md, Grid and cells) so that a value changed there reaches the
// planner: kWallGray, kWallNumber and so on.
#define SVC_PLANNER_CELL(constant, name, number, r, g, b, gray) \
  constexpr std::uint8_t constant##Gray = gray, constant##Number = number;
SVC_V1_CELLS(SVC_PLANNER_CELL)
#undef SVC_PLANNER_CELL

// The search sees this many cells at most before the map is ever this big: a map side is at
// most 1024 cells, so the planner's map never needs more than about 2 * 1024 + 2r a side.
constexpr int kInitialSide = 64;

bool passable(Belief b) {
  return b == Belief::kDirt || b == Belief::kFree;
}

}  // namespace

GreedyPlanner::GreedyPlanner(GreedyPlannerOptions options)
    : options_(options), side_(2 * options.view_radius + 1) {
  if (options.view_radius < 1) {
    // With no neighbour in view, every move would be into the unknown: in terminate mode a
    // planner must never risk a wall.
    throw std::invalid_argument("greedy planner: view_radius must be at least 1, got " +
                                std::to_string(options.view_radius));
  }
  reset();
}

void GreedyPlanner::reset() {
  started_ = false;
  robot_row_ = robot_col_ = 0;
  last_action_ = kStop;
  clear_map();
}

void GreedyPlanner::clear_map() {
  rows_ = cols_ = std::max(kInitialSide, 2 * side_ + 4);
  origin_row_ = rows_ / 2 - robot_row_;
  origin_col_ = cols_ / 2 - robot_col_;
  map_.assign(std::size_t(rows_) * cols_, Belief::kUnknown);
  stamp_.assign(map_.size(), 0);
  came_by_.assign(map_.size(), 0);
  search_stamp_ = 0;
  dirt_known_ = 0;
  path_.clear();
  goal_ = Goal::kNone;
  new_dirt_seen_ = false;
}

Belief GreedyPlanner::belief(int row, int col) const {
  int r = row + origin_row_, c = col + origin_col_;
  if (r < 0 || c < 0 || r >= rows_ || c >= cols_) return Belief::kUnknown;
  return map_[index(row, col)];
}

// Grows the map so that the window around the robot, plus one cell of margin, is inside it.
// Doubling keeps the total copying linear in the final size.
void GreedyPlanner::ensure_window_inside() {
  const int reach = options_.view_radius + 1;
  int top = robot_row_ - reach + origin_row_, bottom = robot_row_ + reach + origin_row_;
  int left = robot_col_ - reach + origin_col_, right = robot_col_ + reach + origin_col_;
  if (top >= 0 && left >= 0 && bottom < rows_ && right < cols_) return;

  int grow_up = top < 0 ? std::max(-top, rows_ / 2) : 0;
  int grow_down = bottom >= rows_ ? std::max(bottom - rows_ + 1, rows_ / 2) : 0;
  int grow_left = left < 0 ? std::max(-left, cols_ / 2) : 0;
  int grow_right = right >= cols_ ? std::max(right - cols_ + 1, cols_ / 2) : 0;
  int new_rows = rows_ + grow_up + grow_down, new_cols = cols_ + grow_left + grow_right;

  std::vector<Belief> grown(std::size_t(new_rows) * new_cols, Belief::kUnknown);
  for (int r = 0; r < rows_; ++r) {
    std::copy_n(map_.begin() + std::ptrdiff_t(r) * cols_, cols_,
                grown.begin() + std::ptrdiff_t(r + grow_up) * new_cols + grow_left);
  }
  map_ = std::move(grown);
  rows_ = new_rows;
  cols_ = new_cols;
  origin_row_ += grow_up;
  origin_col_ += grow_left;
  stamp_.assign(map_.size(), 0);
  came_by_.assign(map_.size(), 0);
  search_stamp_ = 0;
}

Belief GreedyPlanner::decode(std::uint8_t byte, int row, int col) const {
  if (options_.encoding == ObservationEncoding::kGray) {
    switch (byte) {
      case kWallGray:
        return Belief::kWall;
      case kHeavyDirtGray:
        return Belief::kHeavyDirt;
      case kDirtGray:
        return Belief::kDirt;
      case kCleanGray:
      case kVisitedGray:
        return Belief::kFree;
      case kRobotGray:
        break;  // only at the centre, handled by the caller
      default:
        throw std::invalid_argument("greedy planner: grey level " + std::to_string(byte) +
                                    " at window cell (" + std::to_string(row) + ", " +
                                    std::to_string(col) + ") is no cell's");
    }
  } else {
    switch (byte) {
      case kWallNumber:
        return Belief::kWall;
      case kHeavyDirtNumber:
        return Belief::kHeavyDirt;
      case kDirtNumber:
        return Belief::kDirt;
      case kCleanNumber:
      case kVisitedNumber:
        return Belief::kFree;
      case kRobotNumber:
        break;
      default:
        throw std::invalid_argument("greedy planner: cell value " + std::to_string(byte) +
                                    " at window cell (" + std::to_string(row) + ", " +
                                    std::to_string(col) + ") is no cell's");
    }
  }
  throw std::invalid_argument("greedy planner: the robot is drawn at window cell (" +
                              std::to_string(row) + ", " + std::to_string(col) +
                              "), not at the centre");
}

// The world changes only where the robot goes, so a seen cell that now reads differently,
// away from the cell the robot just left, means the map or the dead reckoning is wrong.
bool GreedyPlanner::contradicts_map(const std::uint8_t* frame) const {
  const int r = options_.view_radius;
  int left_row = robot_row_, left_col = robot_col_;
  if (last_action_ != kStop) {
    left_row -= kMoveDRow[last_action_];
    left_col -= kMoveDCol[last_action_];
  }
  for (int wr = 0; wr < side_; ++wr) {
    for (int wc = 0; wc < side_; ++wc) {
      if (wr == r && wc == r) continue;
      int row = robot_row_ + wr - r, col = robot_col_ + wc - r;
      if (row == left_row && col == left_col) continue;
      Belief known = belief(row, col);
      if (known != Belief::kUnknown && known != decode(frame[wr * side_ + wc], wr, wc)) {
        return true;
      }
    }
  }
  return false;
}

void GreedyPlanner::ingest(const std::uint8_t* frame) {
  ensure_window_inside();
  const int r = options_.view_radius;
  for (int wr = 0; wr < side_; ++wr) {
    for (int wc = 0; wc < side_; ++wc) {
      int row = robot_row_ + wr - r, col = robot_col_ + wc - r;
      Belief& known = map_[index(row, col)];
      Belief seen;
      if (wr == r && wc == r) {
        // Under the robot: cleaned if it was dirt, heavy dirt if it was that; the start cell
        // is unseen until the robot steps off it, and is passable whatever it is.
        seen = known == Belief::kHeavyDirt ? Belief::kHeavyDirt : Belief::kFree;
      } else {
        seen = decode(frame[wr * side_ + wc], wr, wc);
      }
      if (seen == known) continue;
      if (known == Belief::kDirt) --dirt_known_;
      if (seen == Belief::kDirt) {
        ++dirt_known_;
        new_dirt_seen_ = true;
      }
      known = seen;
    }
  }
}

bool GreedyPlanner::is_frontier(std::size_t i) const {
  const std::size_t cols = std::size_t(cols_);
  return map_[i - cols] == Belief::kUnknown || map_[i - 1] == Belief::kUnknown ||
         map_[i + 1] == Belief::kUnknown || map_[i + cols] == Belief::kUnknown;
}

bool GreedyPlanner::goal_still_valid() const {
  if (path_.empty()) return false;
  int next = path_.back();
  if (!passable(belief(robot_row_ + kMoveDRow[next], robot_col_ + kMoveDCol[next]))) return false;
  switch (goal_) {
    case Goal::kDirt:
      return belief(goal_cell_.row, goal_cell_.col) == Belief::kDirt;
    case Goal::kFrontier:
      return is_frontier(index(goal_cell_.row, goal_cell_.col));
    case Goal::kNone:
      break;
  }
  return false;
}

// Breadth-first search from the robot over known passable cells, level by level: the nearest
// dirt cells (all of them at that distance, to choose among) and the nearest frontier cell.
void GreedyPlanner::plan() {
  ++plans_;
  path_.clear();
  goal_ = Goal::kNone;
  if (search_stamp_ == std::numeric_limits<std::uint32_t>::max()) {
    std::fill(stamp_.begin(), stamp_.end(), 0);
    search_stamp_ = 0;
  }
  const std::uint32_t stamp = ++search_stamp_;
  const std::ptrdiff_t cols = cols_;
  std::array<std::ptrdiff_t, kNumMoves> offset;
  for (int m = 0; m < kNumMoves; ++m) offset[m] = kMoveDRow[m] * cols + kMoveDCol[m];

  const std::size_t start = index(robot_row_, robot_col_);
  queue_.clear();
  queue_.push_back(std::uint32_t(start));
  stamp_[start] = stamp;
  std::size_t level_begin = 0;
  std::size_t frontier = std::numeric_limits<std::size_t>::max();
  std::size_t dirt = frontier;
  int dirt_neighbours = std::numeric_limits<int>::max();

  while (level_begin < queue_.size()) {
    const std::size_t level_end = queue_.size();
    for (std::size_t q = level_begin; q < level_end; ++q) {
      std::size_t i = queue_[q];
      if (map_[i] == Belief::kDirt && i != start) {
        int n = 0;
        if (options_.prefer_isolated_dirt) {
          for (auto o : offset) n += map_[std::size_t(std::ptrdiff_t(i) + o)] == Belief::kDirt;
        }
        if (n < dirt_neighbours) {
          dirt = i;
          dirt_neighbours = n;
        }
      }
      if (frontier == std::numeric_limits<std::size_t>::max() && is_frontier(i)) frontier = i;
    }
    if (dirt != std::numeric_limits<std::size_t>::max()) break;
    // With no dirt known anywhere, the nearest frontier is the answer; otherwise the search
    // must go on to find the dirt or prove that none can be reached.
    if (dirt_known_ == 0 && frontier != std::numeric_limits<std::size_t>::max()) break;
    for (std::size_t q = level_begin; q < level_end; ++q) {
      std::size_t i = queue_[q];
      for (int m = 0; m < kNumMoves; ++m) {
        auto n = std::size_t(std::ptrdiff_t(i) + offset[m]);
        if (stamp_[n] != stamp && passable(map_[n])) {
          stamp_[n] = stamp;
          came_by_[n] = std::uint8_t(m);
          queue_.push_back(std::uint32_t(n));
        }
      }
    }
    level_begin = level_end;
  }

  std::size_t target = dirt;
  goal_ = Goal::kDirt;
  if (target == std::numeric_limits<std::size_t>::max()) {
    target = frontier;
    goal_ = Goal::kFrontier;
  }
  if (target == std::numeric_limits<std::size_t>::max()) {
    goal_ = Goal::kNone;
    return;
  }
  goal_cell_ = {int(target / std::size_t(cols_)) - origin_row_,
                int(target % std::size_t(cols_)) - origin_col_};
  // Walk back from the target: the first move ends up last, where act() takes it from.
  for (std::size_t i = target; i != start;) {
    int m = came_by_[i];
    path_.push_back(std::uint8_t(m));
    i = std::size_t(std::ptrdiff_t(i) - offset[m]);
  }
}

int GreedyPlanner::act(std::span<const std::uint8_t> observation) {
  const std::size_t frame_size = std::size_t(side_) * side_;
  if (observation.empty() || observation.size() % frame_size != 0) {
    throw std::invalid_argument("greedy planner: an observation of " +
                                std::to_string(observation.size()) +
                                " bytes is not whole frames of " + std::to_string(side_) + "x" +
                                std::to_string(side_) + " cells");
  }
  const std::uint8_t* frame = observation.data() + observation.size() - frame_size;

  if (started_ && last_action_ != kStop) {
    // Dead reckoning: a move succeeds unless it is into a wall (collision: bump). The target
    // was in view, so the map knows which.
    int row = robot_row_ + kMoveDRow[last_action_], col = robot_col_ + kMoveDCol[last_action_];
    if (belief(row, col) == Belief::kWall) {
      ++bumps_;
      last_action_ = kStop;  // nothing was left behind
    } else {
      robot_row_ = row;
      robot_col_ = col;
    }
  }
  if (started_ && contradicts_map(frame)) {
    ++relocalisations_;
    robot_row_ = robot_col_ = 0;
    clear_map();
  }
  started_ = true;
  new_dirt_seen_ = false;
  ingest(frame);

  // Keep the plan unless it is done or blocked, or newly seen dirt could be nearer: new cells
  // are at the window's edge, at least view_radius moves away, so a plan with fewer moves
  // left than that still goes to a nearest dirt cell.
  bool replan = !goal_still_valid();
  if (!replan && new_dirt_seen_) {
    replan = goal_ == Goal::kFrontier || int(path_.size()) > options_.view_radius;
  }
  if (replan) plan();

  if (goal_ == Goal::kNone || path_.empty()) {
    last_action_ = kStop;
    return kStop;
  }
  last_action_ = path_.back();
  path_.pop_back();
  return last_action_;
}

}  // namespace svc::planner
