#include "svc/sim/memory_observation.h"

#include <algorithm>
#include <cstring>

#include "heap_bytes.h"

namespace svc::sim {
namespace {

// Config::memory_planes() counts the planes from svc.proto's layout (svc/v1/vocabulary.h).
static_assert(kNumKnownKinds == SVC_V1_MEMORY_LEVEL_PLANES && SVC_V1_MEMORY_SUMMARY_PLANES == 2,
              "a level is a plane per Known kind, then the two summaries");
static_assert(MemoryObservation::kCompassPlanes == SVC_V1_MEMORY_COMPASS_PLANES &&
                  Compass::kNumTargets == SVC_V1_MEMORY_COMPASS_TARGETS,
              "the compass writes svc.proto's compass planes");

std::uint8_t saturate(std::uint32_t n) {
  return static_cast<std::uint8_t>(std::min<std::uint32_t>(n, 255));
}

}  // namespace

MemoryObservation::MemoryObservation(const Config& config)
    : radius_(config.view_radius),
      side_(config.view_side()),
      level_size_(std::size_t(kNumKnownKinds) * side_ * side_),
      with_compass_(config.memory_compass != 0),
      levels_(config.memory_levels),
      written_origin_(config.memory_levels) {}

void MemoryObservation::reset(const World& world, std::uint8_t* obs) {
  int scale = 1;
  for (BlockGrid& level : levels_) {
    level.reset(scale, radius_, world.height(), world.width());
    scale *= 3;
  }
  explored_.reset(world);
  if (with_compass_) compass_.reset(explored_);
  apply_changes();
  write(world, obs, true);
}

void MemoryObservation::push(const World& world, std::uint8_t* obs) {
  explored_.update(world);
  if (with_compass_) compass_.update(explored_);
  apply_changes();
  write(world, obs, false);
}

void MemoryObservation::apply_changes() {
  changes_.clear();
  const int pad = explored_.pad();
  const int stride = explored_.stride();
  for (const ExploredMap::Change& c : explored_.changes()) {
    const CellChange change{static_cast<int>(c.index / stride) - pad,
                            static_cast<int>(c.index % stride) - pad, c.before, c.after};
    for (BlockGrid& level : levels_) level.change(change.row, change.col, c.before, c.after);
    changes_.push_back(change);
  }
  explored_.clear_changes();
}

void MemoryObservation::write(const World& world, std::uint8_t* obs, bool everything) {
  const Position robot = world.robot();
  for (std::size_t l = 0; l < levels_.size(); ++l) {
    const BlockGrid& level = levels_[l];
    const BlockGrid::Origin origin = level.crop_origin(robot.row, robot.col);
    std::uint8_t* out = obs + l * level_size_;
    if (everything || !(origin == written_origin_[l])) {
      level.crop(origin, out);
      written_origin_[l] = origin;
    } else {
      // The same blocks as last time (the coarse levels, mostly): patch what changed.
      for (const CellChange& c : changes_)
        level.patch(origin, c.row, c.col, c.before, c.after, out);
    }
  }
  const std::size_t plane = std::size_t(side_) * side_;
  std::uint8_t* summaries = obs + levels_.size() * level_size_;
  const std::uint8_t dirt = saturate(explored_.reachable_dirt());
  const std::uint8_t frontier = saturate(explored_.frontier());
  if (everything || dirt != written_dirt_) std::memset(summaries, dirt, plane);
  if (everything || frontier != written_frontier_) std::memset(summaries + plane, frontier, plane);
  written_dirt_ = dirt;
  written_frontier_ = frontier;
  if (!with_compass_) return;

  std::uint8_t* out = summaries + 2 * plane;
  for (int t = 0; t < Compass::kNumTargets; ++t, out += 5 * plane) {
    // Walking towards a target changes its distance at every step, its moves seldom.
    const Compass::Bearing& b = compass_.bearing(static_cast<Compass::Target>(t));
    Compass::Bearing& written = written_bearings_[t];
    const unsigned changed = everything ? 0xFu : unsigned(b.moves ^ written.moves);
    for (int a = 0; a < 4; ++a)
      if ((changed >> a) & 1) std::memset(out + a * plane, (b.moves >> a) & 1 ? 255 : 0, plane);
    const std::uint8_t distance = saturate(b.distance);
    if (everything || distance != saturate(written.distance))
      std::memset(out + 4 * plane, distance, plane);
    written = b;
  }
}

std::size_t MemoryObservation::heap_bytes() const {
  std::size_t n = explored_.heap_bytes() + compass_.heap_bytes() +
                  heap_bytes_of(levels_, changes_, written_origin_);
  for (const BlockGrid& level : levels_) n += level.heap_bytes();
  return n;
}

}  // namespace svc::sim
