// The robot's five actions, in the original simulator's order.
#pragma once

#include <array>
#include <cstdint>
#include <string_view>

namespace svc::sim {

enum class Action : std::uint8_t { kUp = 0, kLeft = 1, kRight = 2, kDown = 3, kStop = 4 };
inline constexpr int kNumActions = 5;
inline constexpr int kNumMoves = 4;  // The actions that move: all but STOP.
inline constexpr std::array<std::string_view, kNumActions> kActionNames = {"UP", "LEFT", "RIGHT",
                                                                           "DOWN", "STOP"};
// Row and column change of each action.
inline constexpr std::array<int, kNumActions> kActionDRow = {-1, 0, 0, 1, 0};
inline constexpr std::array<int, kNumActions> kActionDCol = {0, -1, 1, 0, 0};

constexpr std::string_view action_name(Action a) {
  return kActionNames[static_cast<int>(a)];
}

}  // namespace svc::sim
