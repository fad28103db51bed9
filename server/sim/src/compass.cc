#include "svc/sim/compass.h"

#include "heap_bytes.h"

namespace svc::sim {
namespace {

using Role = DistanceField::Role;

// The roles of UNKNOWN, WALL, HEAVY_DIRT, DIRT, CLEAN, VISITED (Known's order) for one target:
// known dirt or unknown cells, with heavy dirt blocked or passable.
DistanceField::Roles roles(Compass::Target target, bool through_heavy) {
  const Role heavy = through_heavy ? Role::kPassable : Role::kBlocked;
  if (target == Compass::kDirt)
    return {Role::kBlocked, Role::kBlocked, heavy, Role::kTarget, Role::kPassable, Role::kPassable};
  return {Role::kTarget, Role::kBlocked, heavy, Role::kPassable, Role::kPassable, Role::kPassable};
}
static_assert(static_cast<int>(Known::kUnknown) == 0 && static_cast<int>(Known::kWall) == 1 &&
                  static_cast<int>(Known::kHeavyDirt) == 2 && static_cast<int>(Known::kDirt) == 3 &&
                  static_cast<int>(Known::kClean) == 4 && static_cast<int>(Known::kVisited) == 5,
              "roles() lists the Known kinds in this order");

}  // namespace

Compass::Compass()
    : around_{DistanceField(roles(kDirt, false)), DistanceField(roles(kFrontier, false))},
      through_{DistanceField(roles(kDirt, true)), DistanceField(roles(kFrontier, true))} {}

void Compass::reset(const ExploredMap& map) {
  for (int t = 0; t < kNumTargets; ++t) {
    around_[t].reset(map.padded_kinds().size(), map.stride());
    around_[t].update(map.padded_kinds(), map.changes());
    through_built_[t] = false;
  }
  aim(map);
}

void Compass::update(const ExploredMap& map) {
  const auto changes = map.changes();
  // Nothing changed and the robot stayed (a bump, STOP): the bearings stand.
  if (changes.empty() && map.robot_index() == robot_) return;
  for (int t = 0; t < kNumTargets; ++t) {
    around_[t].update(map.padded_kinds(), changes);
    if (through_built_[t]) through_[t].defer(changes);
  }
  aim(map);
}

void Compass::build_through(const ExploredMap& map, int t) {
  // From an unknown map, every known cell a change.
  const std::span<const Known> kinds = map.padded_kinds();
  known_.clear();
  for (std::size_t i = 0; i < kinds.size(); ++i)
    if (kinds[i] != Known::kUnknown)
      known_.push_back({static_cast<std::uint32_t>(i), Known::kUnknown, kinds[i]});
  through_[t].reset(kinds.size(), map.stride());
  through_[t].update(kinds, known_);
  through_built_[t] = true;
}

void Compass::aim(const ExploredMap& map) {
  robot_ = map.robot_index();
  const std::span<const Known> kinds = map.padded_kinds();
  const std::ptrdiff_t stride = map.stride();
  const std::size_t up = robot_ - stride, left = robot_ - 1, right = robot_ + 1,
                    down = robot_ + stride;
  // The moves into known cells one move nearer than the robot's (at d - 1: a target or
  // passable), bit a for action a, without a branch per move: which they are is anyone's
  // guess from one step to the next.
  auto bearing = [&](const DistanceField& field) -> Bearing {
    // The robot's cell reads VISITED, never a target: its distance is 1 or more, or none.
    const std::uint32_t d = field.distance(robot_);
    if (d == DistanceField::kNone || d == 0) return {};
    auto nearer = [&](std::size_t n) {
      return unsigned(field.at(n, d - 1) & (kinds[n] != Known::kUnknown));
    };
    return {static_cast<std::uint8_t>(nearer(up) | nearer(left) << 1 | nearer(right) << 2 |
                                      nearer(down) << 3),
            d};
  };
  for (int t = 0; t < kNumTargets; ++t) {
    bearings_[t] = bearing(around_[t]);
    if (bearings_[t].distance) continue;
    // No way around heavy dirt: through it, with that field brought up to date (or built,
    // the first time in the episode it is asked).
    if (through_built_[t])
      through_[t].catch_up(kinds);
    else
      build_through(map, t);
    bearings_[t] = bearing(through_[t]);
  }
}

std::size_t Compass::heap_bytes() const {
  std::size_t n = heap_bytes_of(known_);
  for (int t = 0; t < kNumTargets; ++t) n += around_[t].heap_bytes() + through_[t].heap_bytes();
  return n;
}

}  // namespace svc::sim
