// Moves from every cell of the explored map to the nearest target, kept up to date as cells
// change instead of searched afresh: the compass's distances (compass.h). Each Known kind has
// a role: a target (distance 0), passable (one more than its nearest neighbour) or blocked
// (no distance, and no path through it). A step changes a few cells, and the distances that
// change with them are a few cells too (on 100x100 random walks, under one cell a step for
// dirt and three to five for the frontier, measured): the update touches those and their
// neighbours only, so that the robot's answer is a lookup after every move.
//
// The update is the textbook one for a breadth-first field under changes: first every cell
// that lost all of its shortest ways to a target (a removed target, a cell that became
// blocked) gives up its distance, level by level from the nearest - in order, so that a cell
// asks for another way in only once every cell of the level below has said whether it is
// still one; then those cells, newly passable ones and new targets take the best of their
// neighbours, and the decrease spreads outwards. Levels are kept in order by merging a
// sorted list of seeds with the FIFO queue of what they reach (each entry one level more
// than what queued it).
#pragma once

#include <array>
#include <cstdint>
#include <limits>
#include <span>
#include <vector>

#include "svc/sim/explored_map.h"

namespace svc::sim {

class DistanceField {
 public:
  enum class Role : std::uint8_t { kBlocked, kPassable, kTarget };
  using Roles = std::array<Role, kNumKnownKinds>;
  static constexpr std::uint32_t kNone = std::numeric_limits<std::uint32_t>::max() - 1;

  explicit DistanceField(const Roles& roles) : roles_(roles) {}

  // A grid of `cells` cells, `stride` a row, all UNKNOWN.
  void reset(std::size_t cells, std::ptrdiff_t stride);
  // After the grid changed to `kinds` by `changes`, each cell at most once. Cells on the grid's
  // outer rows and columns must never change nor be passable, so that no neighbour looked at
  // lies outside it (the explored map's outermost cells stay UNKNOWN: no window reaches them).
  void update(std::span<const Known> kinds, std::span<const ExploredMap::Change> changes);

  // For a field read rarely: keeps `changes` to apply at catch_up(), each cell's first kind
  // before standing for all of its changes until then.
  void defer(std::span<const ExploredMap::Change> changes);
  // Applies what defer() kept, in one update.
  void catch_up(std::span<const Known> kinds);

  // Moves from padded cell `index` to the nearest target; kNone when none can be reached.
  std::uint32_t distance(std::size_t index) const {
    const std::uint32_t d = distance_[index];
    return d == kBlocked ? kNone : d;
  }
  // distance(index) == d, for a finite d, without telling blocked cells apart.
  bool at(std::size_t index, std::uint32_t d) const { return distance_[index] == d; }
  Role role(Known kind) const { return roles_[static_cast<int>(kind)]; }

  std::size_t heap_bytes() const;  // as World's

 private:
  struct Entry {
    std::uint32_t index, distance;
  };
  void sort_by_distance(std::vector<Entry>& entries);
  // Visits `seeds` and what the visits queue in `queue_` (each one level further than its
  // visitor), in the order of their distances if `sort`, or if `seeds` are sorted already;
  // returns how many were queued.
  template <class Visit>
  std::size_t by_level(std::vector<Entry>& seeds, Visit&& visit, bool sort);
  // Gives up the distances that rested only on what `raise_` holds: the cells that did so
  // are the first `returned` entries of `queue_`.
  std::size_t raise();
  // Spreads the distances of `lower_` to every cell they shorten.
  void lower();

  // A blocked cell's distance: above every other, so that the updates tell it from a passable
  // cell without looking at its kind (a passable one no target can be reached from is kNone).
  static constexpr std::uint32_t kBlocked = kNone + 1;
  static_assert(kNone == std::numeric_limits<std::uint32_t>::max() - 1);

  Roles roles_;
  std::array<std::ptrdiff_t, 4> neighbours_{};
  std::vector<std::uint32_t> distance_;
  // Seeds of the two passes, the FIFO queue they feed, and the changed cells to take their
  // neighbours' best after raise(); kept to reuse their storage.
  std::vector<Entry> raise_, lower_, queue_;
  std::vector<std::uint32_t> recompute_;
  std::vector<std::uint32_t> counts_;  // sort_by_distance()'s
  std::vector<Entry> sorted_;
  // What defer() keeps, and which cells it holds.
  std::vector<ExploredMap::Change> deferred_;
  std::vector<std::uint8_t> is_deferred_;
};

}  // namespace svc::sim
