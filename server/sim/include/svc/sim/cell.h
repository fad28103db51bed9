// The kinds of cell in the world, with the colours of SPEC.md's table.
#pragma once

#include <array>
#include <cstdint>
#include <string_view>

namespace svc::sim {

// Numbered as in the wire protocol's `Cell` enum and the `cells` observation mode.
enum class Cell : std::uint8_t {
  kWall = 0,
  kHeavyDirt = 1,
  kDirt = 2,
  kClean = 3,
  kVisited = 4,
  kRobot = 5,  // Drawn where the robot is; never stored in the world.
};
inline constexpr int kNumCellKinds = 6;

struct Rgb {
  std::uint8_t r, g, b;
  friend constexpr bool operator==(Rgb, Rgb) = default;
};

// Indexed by Cell. The grey levels are BT.601 luma of the colours, as the paper turns its
// camera view to grey: round(0.299 R + 0.587 G + 0.114 B).
inline constexpr std::array<Rgb, kNumCellKinds> kCellRgb = {{
    {0, 0, 0},        // wall: black
    {0, 0, 255},      // heavy dirt: blue
    {0, 255, 0},      // dirt: green
    {255, 255, 255},  // clean: white
    {255, 255, 0},    // visited: yellow
    {255, 0, 0},      // robot: red
}};
inline constexpr std::array<std::uint8_t, kNumCellKinds> kCellGray = {0, 29, 150, 255, 226, 76};
inline constexpr std::array<std::string_view, kNumCellKinds> kCellNames = {
    "WALL", "HEAVY_DIRT", "DIRT", "CLEAN", "VISITED", "ROBOT"};

constexpr Rgb cell_rgb(Cell c) {
  return kCellRgb[static_cast<int>(c)];
}
constexpr std::uint8_t cell_gray(Cell c) {
  return kCellGray[static_cast<int>(c)];
}
constexpr std::string_view cell_name(Cell c) {
  return kCellNames[static_cast<int>(c)];
}

}  // namespace svc::sim
