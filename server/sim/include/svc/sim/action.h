// The robot's five actions, in the original simulator's order, as svc.proto's `Action`
// defines them: svc/v1/vocabulary.h is generated from its descriptors, so the numbers, names
// and each move's row and column offset are written in svc.proto alone (docs/world.md,
// Actions).
#pragma once

#include <array>
#include <cstdint>
#include <string_view>

#include "svc/v1/vocabulary.h"

namespace svc::sim {

#define SVC_SIM_ACTION_ENUMERATOR(constant, name, number, row, col) constant = number,
enum class Action : std::uint8_t { SVC_V1_ACTIONS(SVC_SIM_ACTION_ENUMERATOR) };
#undef SVC_SIM_ACTION_ENUMERATOR
#define SVC_SIM_COUNT_ACTION(constant, name, number, row, col) +1
inline constexpr int kNumActions = 0 SVC_V1_ACTIONS(SVC_SIM_COUNT_ACTION);
#undef SVC_SIM_COUNT_ACTION
inline constexpr int kNumMoves = SVC_V1_MOVES;  // The actions that move: all but STOP.
#define SVC_SIM_ACTION_NAME(constant, name, number, row, col) std::string_view{name},
inline constexpr std::array<std::string_view, kNumActions> kActionNames = {
    SVC_V1_ACTIONS(SVC_SIM_ACTION_NAME)};
#undef SVC_SIM_ACTION_NAME
// Row and column change of each action.
inline constexpr std::array<int, kNumActions> kActionDRow = {SVC_V1_ACTION_ROWS};
inline constexpr std::array<int, kNumActions> kActionDCol = {SVC_V1_ACTION_COLS};

static_assert(kNumActions == 5 && kNumMoves == 4 && static_cast<int>(Action::kStop) == 4,
              "Env::step() and VectorEnv name the actions 0..4 in their errors");

}  // namespace svc::sim
