#include "svc/sim/world.h"

#include <algorithm>

#include "heap_bytes.h"

namespace svc::sim {

World::World(const Config& config, const Map& map, Position start) : config_(&config) {
  reset(map, start);
}

void World::reset(const Map& map, Position start) {
  height_ = map.height;
  width_ = map.width;
  pad_ = config_->view_radius;
  stride_ = width_ + 2 * pad_;
  const std::size_t padded = std::size_t(height_ + 2 * pad_) * stride_;
  cells_.assign(padded, Cell::kWall);
  gray_.assign(padded, cell_gray(Cell::kWall));
  visits_.assign(padded, 0);
  stats_ = EpisodeStats{};
  ended_ = false;
  std::uint32_t walls = 0, dirt = 0;
  for (int r = 0; r < height_; ++r) {
    const std::size_t row = std::size_t(r + pad_) * stride_ + pad_;
    const Cell* src = &map.cells[std::size_t(r) * width_];
    for (int c = 0; c < width_; ++c) {
      const Cell cell = src[c];
      cells_[row + c] = cell;
      gray_[row + c] = cell_gray(cell);
      walls += cell == Cell::kWall;
      dirt += cell == Cell::kDirt;
    }
  }
  stats_.free_cells = std::uint32_t(height_) * width_ - walls;
  for (int a = 0; a < kNumActions; ++a) offsets_[a] = kActionDRow[a] * stride_ + kActionDCol[a];

  // The robot is switched on where it stands: that cell counts as visited, and dirt there is
  // swept before the episode starts (it is in neither initial_dirt nor cleaned).
  robot_ = std::size_t(start.row + pad_) * stride_ + start.col + pad_;
  Cell& here = cells_[robot_];
  if (here == Cell::kDirt) --dirt;
  if (here == Cell::kDirt || here == Cell::kClean) {
    here = Cell::kVisited;
    gray_[robot_] = cell_gray(Cell::kVisited);
  }
  visits_[robot_] = 1;
  stats_.visited_cells = 1;
  stats_.initial_dirt = stats_.dirt_left = dirt;
}

void World::enter(std::size_t index, Cell becomes) {
  cells_[index] = becomes;
  gray_[index] = cell_gray(becomes);
}

void World::prefetch(Action action) const {
  if (ended_ || action == Action::kStop) return;
  const int move = static_cast<int>(action);
  const std::size_t target = robot_ + offsets_[move];
  __builtin_prefetch(&cells_[target]);
  __builtin_prefetch(&visits_[target]);
  // A move up or down brings a new row into the window, at the pad's distance beyond the
  // target: both ends of it (a row of the window can straddle two cache lines).
  // (A move into the border's wall has it outside the grid: nothing to ask for then.)
  const std::ptrdiff_t edge = std::ptrdiff_t(target) + std::ptrdiff_t(pad_) * offsets_[move];
  if (kActionDRow[move] != 0 && edge >= pad_ && edge + pad_ < std::ptrdiff_t(gray_.size())) {
    __builtin_prefetch(gray_.data() + (edge - pad_));
    __builtin_prefetch(gray_.data() + (edge + pad_));
  }
}

StepOutcome World::step(Action action) {
  const Config& cfg = *config_;
  StepOutcome out;
  ++stats_.steps;
  if (action == Action::kStop) {
    out.reward = cfg.stop_penalty_per_dirt * stats_.dirt_left;
    out.terminated = true;
  } else {
    const std::size_t target = robot_ + offsets_[static_cast<int>(action)];
    const Cell cell = cells_[target];
    if (cell == Cell::kWall) {
      ++stats_.collisions;
      if (cfg.collision == Collision::kBump) {
        out.reward = cfg.bump_penalty;
      } else {
        out.reward = cfg.wall_penalty_per_dirt * stats_.dirt_left;
        out.terminated = true;
      }
    } else {
      robot_ = target;
      const int earlier_visits = visits_[target];
      switch (cell) {
        case Cell::kDirt:
          out.reward = cfg.reward_dirt;
          ++stats_.cleaned;
          --stats_.dirt_left;
          enter(target, Cell::kVisited);
          break;
        case Cell::kClean:
          out.reward = cfg.reward_clean;
          ++stats_.wasted_moves;
          enter(target, Cell::kVisited);
          break;
        case Cell::kVisited:
          out.reward = std::max(cfg.reward_visited_min,
                                cfg.reward_visited + cfg.reward_revisit * earlier_visits);
          ++stats_.wasted_moves;
          break;
        default:  // heavy dirt stays: the robot cannot clean it
          out.reward = cfg.reward_heavy_dirt;
          ++stats_.wasted_moves;
          ++stats_.heavy_entries;
          break;
      }
      if (earlier_visits == 0) ++stats_.visited_cells;
      if (earlier_visits < 255) visits_[target] = static_cast<std::uint8_t>(earlier_visits + 1);
    }
  }
  stats_.episode_return += out.reward;
  out.truncated = !out.terminated && stats_.steps >= static_cast<std::uint32_t>(cfg.max_steps);
  ended_ = out.terminated || out.truncated;
  return out;
}

Position World::robot() const {
  const int padded_row = static_cast<int>(robot_ / stride_);
  const int padded_col = static_cast<int>(robot_ % stride_);
  return {padded_row - pad_, padded_col - pad_};
}

Cell World::cell(int row, int col) const {
  if (row < 0 || col < 0 || row >= height_ || col >= width_) return Cell::kWall;
  return cells_[std::size_t(row + pad_) * stride_ + col + pad_];
}

int World::visits(int row, int col) const {
  if (row < 0 || col < 0 || row >= height_ || col >= width_) return 0;
  return visits_[std::size_t(row + pad_) * stride_ + col + pad_];
}

std::size_t World::heap_bytes() const {
  return heap_bytes_of(cells_, gray_, visits_);
}

}  // namespace svc::sim
