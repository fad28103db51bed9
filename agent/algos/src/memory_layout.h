// Where things are in an observation, for the code that reads one without the simulator:
// the memory observation's planes (svc.proto, OBSERVATION_MODE_MEMORY; svc/v1/vocabulary.h)
// and each cell kind's grey level. One place, so that the encodings (features.cc), the
// observation queries and the shaping read the same layout.
#pragma once

#include <cstdint>

#include "svc/agent/features.h"
#include "svc/v1/vocabulary.h"

namespace svc::agent::memory_layout {

// A level's planes, one per MemoryKind; after the levels the summaries, reachable known dirt
// then frontier; then the compass's, for each target a plane per move and one for its
// distance.
inline constexpr int kLevelPlanes = SVC_V1_MEMORY_LEVEL_PLANES;
inline constexpr int kCompassTargets = SVC_V1_MEMORY_COMPASS_TARGETS;
inline constexpr int kCompassTargetPlanes = SVC_V1_MEMORY_COMPASS_TARGET_PLANES;

inline int summary_plane(const FeatureSpec& s) {
  return kLevelPlanes * s.levels;
}
inline int compass_plane(const FeatureSpec& s) {
  return summary_plane(s) + SVC_V1_MEMORY_SUMMARY_PLANES;
}

// The grey level of the cell kind numbered `number` (svc.proto's Cell), 0 for none.
constexpr std::uint8_t cell_gray(int number) {
#define SVC_CELL_GRAY(constant, name, cell_number, r, g, b, gray) \
  if (number == cell_number) return gray;
  SVC_V1_CELLS(SVC_CELL_GRAY)
#undef SVC_CELL_GRAY
  return 0;
}

}  // namespace svc::agent::memory_layout
