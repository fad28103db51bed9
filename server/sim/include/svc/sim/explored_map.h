// What the robot knows of its world in one episode: every cell its sensor has shown it, as
// last seen, and nothing it has not seen. Cells change only where the robot is, which it
// always sees, so on seen cells this map is exact. Beside it, kept incrementally: the cells
// reachable from the robot through known non-wall cells, the known dirt among them, and the
// frontier (unknown cells next to a reachable one). Both counts zero means nothing more can
// be found or cleaned.
#pragma once

#include <array>
#include <cstdint>
#include <span>
#include <string_view>
#include <vector>

#include "svc/sim/cell.h"
#include "svc/sim/world.h"
#include "svc/v1/vocabulary.h"

namespace svc::sim {

// A cell as the robot knows it: svc.proto's MemoryKind (UNKNOWN, then the kinds a cell is
// stored as), numbered as the memory observation's planes of one level.
#define SVC_SIM_KNOWN_ENUMERATOR(constant, name, number) constant = number,
enum class Known : std::uint8_t { SVC_V1_MEMORY_KINDS(SVC_SIM_KNOWN_ENUMERATOR) };
#undef SVC_SIM_KNOWN_ENUMERATOR
#define SVC_SIM_COUNT_KNOWN(constant, name, number) +1
inline constexpr int kNumKnownKinds = 0 SVC_V1_MEMORY_KINDS(SVC_SIM_COUNT_KNOWN);
#undef SVC_SIM_COUNT_KNOWN
#define SVC_SIM_KNOWN_NAME(constant, name, number) std::string_view{name},
inline constexpr std::array<std::string_view, kNumKnownKinds> kKnownNames = {
    SVC_V1_MEMORY_KINDS(SVC_SIM_KNOWN_NAME)};
#undef SVC_SIM_KNOWN_NAME

// A seen cell's kind: Cell's numbering shifted by one to make room for UNKNOWN.
constexpr Known known(Cell c) {
  return static_cast<Known>(static_cast<int>(c) + 1);
}
static_assert(known(Cell::kWall) == Known::kWall && known(Cell::kHeavyDirt) == Known::kHeavyDirt &&
                  known(Cell::kDirt) == Known::kDirt && known(Cell::kClean) == Known::kClean &&
                  known(Cell::kVisited) == Known::kVisited && kNumKnownKinds == 6,
              "svc.proto's MemoryKind must be UNKNOWN, then Cell's stored kinds in Cell's order");

class ExploredMap {
 public:
  // One seen cell changing kind, for whoever keeps summaries of the map (the observation's
  // block counts): `index` is in World's padded layout.
  struct Change {
    std::uint32_t index;
    Known before, after;
  };

  // Forgets everything, then sees the first window; the robot's cell is VISITED.
  void reset(const World& world);
  // After a step of `world`: the cell the robot left reads what the world holds there, the
  // cell it entered is VISITED, and the row or column entering the window is seen. After a
  // bump or STOP the robot has not moved, and nothing changes.
  void update(const World& world);

  // Map coordinates; the map and the `pad()` cells around it (what a window can show).
  // Anything further out is UNKNOWN.
  Known at(int row, int col) const;
  bool reachable(int row, int col) const;

  std::uint32_t reachable_dirt() const { return reachable_dirt_; }
  std::uint32_t frontier() const { return frontier_; }

  // The changes since the last clear_changes() (reset() records the whole first window).
  std::span<const Change> changes() const { return changes_; }
  void clear_changes() { changes_.clear(); }

  // World's padded layout, the same indices as World::padded_cells().
  int pad() const { return pad_; }
  int stride() const { return stride_; }
  std::span<const Known> padded_kinds() const { return kinds_; }
  std::size_t robot_index() const { return robot_; }

  std::size_t heap_bytes() const;  // as World's

 private:
  enum Flag : std::uint8_t { kReachable = 1, kFrontier = 2 };

  void set(std::size_t index, Known kind);
  // A cell inside a window becomes known, as the world holds it.
  void see(std::size_t index, const Cell* world_cells);
  // Grows the reachable set from `start` (known, not wall) through known non-wall cells.
  void flood(std::size_t start);
  bool touches_reachable(std::size_t index) const;
  std::size_t padded_index(int row, int col) const;

  int height_ = 0, width_ = 0, pad_ = 0, stride_ = 0;
  std::vector<Known> kinds_;
  std::vector<std::uint8_t> flags_;
  std::size_t robot_ = 0;
  std::uint32_t reachable_dirt_ = 0, frontier_ = 0;
  std::array<std::ptrdiff_t, 4> neighbours_{};
  std::vector<std::uint32_t> stack_;  // flood()'s, kept to reuse its storage
  std::vector<Change> changes_;
};

}  // namespace svc::sim
