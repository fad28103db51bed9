#include "svc/agent/observation_queries.h"

#include <algorithm>
#include <cstddef>

#include "memory_layout.h"
#include "svc/v1/vocabulary.h"

namespace svc::agent {
namespace {

using namespace memory_layout;  // the memory observation's planes, the cells' grey levels
constexpr int kMoves = SVC_V1_MOVES;
static_assert(SVC_V1_MEMORY_SUMMARY_PLANES == 2, "memory_summaries reads two summaries");

// Each move's row and column offset (svc.proto's Action), indexed by action.
constexpr int kMoveRow[] = {SVC_V1_ACTION_ROWS};
constexpr int kMoveCol[] = {SVC_V1_ACTION_COLS};

constexpr std::uint8_t kWallGray = cell_gray(v1::CELL_WALL);
constexpr int cells_of_gray(int level) {
  int n = 0;
#define SVC_COUNT_GRAY(constant, name, number, r, g, b, gray) \
  if (gray == level) ++n;
  SVC_V1_CELLS(SVC_COUNT_GRAY)
#undef SVC_COUNT_GRAY
  return n;
}
// blocked_moves() reads a grey byte at the wall's level as a wall; that agrees with the
// one-hot encoding's channel table (features.cc) only while no other cell kind shares it.
static_assert(cells_of_gray(kWallGray) == 1, "the wall's grey level must be its own");

}  // namespace

int bumped_move(std::span<const std::uint8_t> observation, std::span<const std::uint8_t> previous,
                const FeatureSpec& spec, int last_action) {
  if (last_action < 0 || last_action >= kMoves) return -1;
  if (spec.encoding == Encoding::kMemory) {
    const auto window = static_cast<std::size_t>(kLevelPlanes * spec.frame_cells);
    if (previous.size() < window || observation.size() < window) return -1;
    return std::equal(observation.begin(), observation.begin() + window, previous.begin())
               ? last_action
               : -1;
  }
  if (spec.frames < 2) return -1;
  const auto* newest = observation.data() + (spec.frames - 1) * spec.frame_cells;
  const auto* before = newest - spec.frame_cells;
  return std::equal(newest, newest + spec.frame_cells, before) ? last_action : -1;
}

MemorySummaries memory_summaries(std::span<const std::uint8_t> observation,
                                 const FeatureSpec& spec) {
  const std::size_t plane = static_cast<std::size_t>(spec.frame_cells);
  const std::size_t first = static_cast<std::size_t>(summary_plane(spec)) * plane;
  return {observation[first], observation[first + plane]};
}

std::uint8_t blocked_moves(std::span<const std::uint8_t> observation, const FeatureSpec& spec) {
  const int c = spec.side / 2;
  const std::uint8_t* plane = spec.encoding == Encoding::kMemory
                                  ? observation.data() + v1::MEMORY_KIND_WALL * spec.frame_cells
                                  : observation.data() + (spec.frames - 1) * spec.frame_cells;
  std::uint8_t blocked = 0;
  for (int a = 0; a < kMoves; ++a) {
    const std::uint8_t v = plane[(c + kMoveRow[a]) * spec.side + c + kMoveCol[a]];
    const bool wall = spec.encoding == Encoding::kMemory ? v != 0 : v == kWallGray;
    blocked |= static_cast<std::uint8_t>(wall) << a;
  }
  return blocked;
}

bool walled_in(std::span<const std::uint8_t> observation, const FeatureSpec& spec) {
  return blocked_moves(observation, spec) == 0xF;
}

std::uint8_t compass_actions(std::span<const std::uint8_t> observation, const FeatureSpec& spec) {
  if (spec.encoding != Encoding::kMemory || !spec.compass) return 0;
  const std::uint8_t* c =
      observation.data() + static_cast<std::size_t>(compass_plane(spec)) * spec.frame_cells;
  for (int target = 0; target < kCompassTargets; ++target) {  // dirt, then frontier
    std::uint8_t moves = 0;
    for (int a = 0; a < kMoves; ++a)
      if (c[static_cast<std::size_t>(kCompassTargetPlanes * target + a) * spec.frame_cells])
        moves |= static_cast<std::uint8_t>(1u << a);
    if (moves) return moves;
  }
  return static_cast<std::uint8_t>(1u << kStopAction);
}

}  // namespace svc::agent
