#include "svc/sim/explored_map.h"

#include "heap_bytes.h"

namespace svc::sim {

void ExploredMap::reset(const World& world) {
  height_ = world.height();
  width_ = world.width();
  pad_ = world.pad();
  stride_ = world.stride();
  const std::size_t padded = std::size_t(height_ + 2 * pad_) * stride_;
  kinds_.assign(padded, Known::kUnknown);
  flags_.assign(padded, 0);
  reachable_dirt_ = frontier_ = 0;
  neighbours_ = {-std::ptrdiff_t(stride_), -1, 1, std::ptrdiff_t(stride_)};
  changes_.clear();

  robot_ = world.robot_index();
  const Cell* cells = world.padded_cells();
  const std::size_t origin = robot_ - std::size_t(pad_) * stride_ - pad_;
  const int side = 2 * pad_ + 1;
  // Nothing is reachable yet, so seeing floods nothing; the robot's cell then floods it all.
  for (int y = 0; y < side; ++y) {
    for (int x = 0; x < side; ++x) {
      const std::size_t i = origin + std::size_t(y) * stride_ + x;
      if (i != robot_) see(i, cells);
    }
  }
  set(robot_, Known::kVisited);
  flood(robot_);
}

void ExploredMap::update(const World& world) {
  const std::size_t now = world.robot_index();
  if (now == robot_) return;
  const Cell* cells = world.padded_cells();
  // The cell left behind is VISITED in the world, or heavy dirt, which stays.
  set(robot_, known(cells[robot_]));
  // The cell entered is next to the one left, so it was in the window, known and reachable.
  if (kinds_[now] == Known::kDirt) --reachable_dirt_;
  set(now, Known::kVisited);
  const std::ptrdiff_t delta = std::ptrdiff_t(now) - std::ptrdiff_t(robot_);
  robot_ = now;

  // One step moves the window by one row or column: only its new edge is new.
  const std::ptrdiff_t r = pad_;
  const std::ptrdiff_t stride = stride_;
  std::ptrdiff_t first, along;
  if (delta == -stride || delta == stride) {
    first = std::ptrdiff_t(now) + (delta > 0 ? r : -r) * stride - r;
    along = 1;
  } else {
    first = std::ptrdiff_t(now) + (delta > 0 ? r : -r) - r * stride;
    along = stride;
  }
  for (std::ptrdiff_t k = 0; k <= 2 * r; ++k) see(std::size_t(first + k * along), cells);
}

void ExploredMap::set(std::size_t index, Known kind) {
  const Known before = kinds_[index];
  if (before == kind) return;
  kinds_[index] = kind;
  changes_.push_back({static_cast<std::uint32_t>(index), before, kind});
}

void ExploredMap::see(std::size_t index, const Cell* world_cells) {
  if (kinds_[index] != Known::kUnknown) return;  // seen before, and unchanged since
  const Known kind = known(world_cells[index]);
  set(index, kind);
  if (flags_[index] & kFrontier) {
    flags_[index] &= ~kFrontier;
    --frontier_;
  }
  if (kind != Known::kWall && touches_reachable(index)) flood(index);
}

bool ExploredMap::touches_reachable(std::size_t index) const {
  for (std::ptrdiff_t d : neighbours_) {
    if (flags_[index + d] & kReachable) return true;
  }
  return false;
}

void ExploredMap::flood(std::size_t start) {
  // Known non-wall cells lie inside the map (outside reads as wall), so every neighbour
  // looked at here is inside the padded storage.
  flags_[start] |= kReachable;
  stack_.assign(1, static_cast<std::uint32_t>(start));
  while (!stack_.empty()) {
    const std::size_t i = stack_.back();
    stack_.pop_back();
    if (kinds_[i] == Known::kDirt) ++reachable_dirt_;
    for (std::ptrdiff_t d : neighbours_) {
      const std::size_t n = i + d;
      const Known kind = kinds_[n];
      if (kind == Known::kUnknown) {
        if (!(flags_[n] & kFrontier)) {
          flags_[n] |= kFrontier;
          ++frontier_;
        }
      } else if (kind != Known::kWall && !(flags_[n] & kReachable)) {
        flags_[n] |= kReachable;
        stack_.push_back(static_cast<std::uint32_t>(n));
      }
    }
  }
}

std::size_t ExploredMap::padded_index(int row, int col) const {
  return std::size_t(row + pad_) * stride_ + col + pad_;
}

Known ExploredMap::at(int row, int col) const {
  if (row < -pad_ || col < -pad_ || row >= height_ + pad_ || col >= width_ + pad_) {
    return Known::kUnknown;
  }
  return kinds_[padded_index(row, col)];
}

bool ExploredMap::reachable(int row, int col) const {
  if (row < -pad_ || col < -pad_ || row >= height_ + pad_ || col >= width_ + pad_) return false;
  return flags_[padded_index(row, col)] & kReachable;
}

std::size_t ExploredMap::heap_bytes() const {
  return heap_bytes_of(kinds_, flags_, stack_, changes_);
}

}  // namespace svc::sim
