// The kinds of cell in the world, with the colours and grey levels of docs/world.md, Grid and
// cells, as svc.proto's `Cell` enum defines them: svc/v1/vocabulary.h is generated from its
// descriptors, so the numbers, names, colours and grey levels are written in svc.proto alone.
#pragma once

#include <array>
#include <cstdint>
#include <string_view>

#include "svc/v1/vocabulary.h"

namespace svc::sim {

// Numbered as in the wire protocol's `Cell` enum and the `cells` observation mode. kRobot is
// drawn where the robot is, never stored in the world.
#define SVC_SIM_CELL_ENUMERATOR(constant, name, number, r, g, b, gray) constant = number,
enum class Cell : std::uint8_t { SVC_V1_CELLS(SVC_SIM_CELL_ENUMERATOR) };
#undef SVC_SIM_CELL_ENUMERATOR

#define SVC_SIM_COUNT_CELL(constant, name, number, r, g, b, gray) +1
inline constexpr int kNumCellKinds = 0 SVC_V1_CELLS(SVC_SIM_COUNT_CELL);
#undef SVC_SIM_COUNT_CELL

struct Rgb {
  std::uint8_t r, g, b;
  friend constexpr bool operator==(Rgb, Rgb) = default;
};

// Indexed by Cell. The grey levels are BT.601 luma of the colours, as the paper turns its
// camera view to grey: round(0.299 R + 0.587 G + 0.114 B).
#define SVC_SIM_CELL_RGB(constant, name, number, r, g, b, gray) Rgb{r, g, b},
inline constexpr std::array<Rgb, kNumCellKinds> kCellRgb = {SVC_V1_CELLS(SVC_SIM_CELL_RGB)};
#undef SVC_SIM_CELL_RGB
#define SVC_SIM_CELL_GRAY(constant, name, number, r, g, b, gray) std::uint8_t{gray},
inline constexpr std::array<std::uint8_t, kNumCellKinds> kCellGray = {
    SVC_V1_CELLS(SVC_SIM_CELL_GRAY)};
#undef SVC_SIM_CELL_GRAY
#define SVC_SIM_CELL_NAME(constant, name, number, r, g, b, gray) std::string_view{name},
inline constexpr std::array<std::string_view, kNumCellKinds> kCellNames = {
    SVC_V1_CELLS(SVC_SIM_CELL_NAME)};
#undef SVC_SIM_CELL_NAME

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
