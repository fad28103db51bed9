#include "svc/sim/sensor.h"

#include <cstring>

namespace svc::sim {
namespace {

// Padding equals the view radius, so every window row is a contiguous run of the padded grid.
template <typename T>
const T* window_origin(const World& world, const T* padded, int radius) {
  return padded + world.robot_index() - std::size_t(radius) * world.stride() - radius;
}

}  // namespace

void read_window(const Config& config, const World& world, std::uint8_t* out) {
  const int r = config.view_radius;
  const int side = config.view_side();
  const std::size_t stride = world.stride();
  switch (config.observation) {
    case ObservationMode::kGray: {
      const std::uint8_t* src = window_origin(world, world.padded_gray(), r);
      for (int y = 0; y < side; ++y) std::memcpy(out + y * side, src + y * stride, side);
      out[r * side + r] = cell_gray(Cell::kRobot);
      break;
    }
    case ObservationMode::kCells: {
      const Cell* src = window_origin(world, world.padded_cells(), r);
      for (int y = 0; y < side; ++y) std::memcpy(out + y * side, src + y * stride, side);
      out[r * side + r] = static_cast<std::uint8_t>(Cell::kRobot);
      break;
    }
    case ObservationMode::kRgb: {
      const Cell* src = window_origin(world, world.padded_cells(), r);
      for (int y = 0; y < side; ++y) {
        for (int x = 0; x < side; ++x) {
          const Cell cell = (y == r && x == r) ? Cell::kRobot : src[y * stride + x];
          const Rgb rgb = cell_rgb(cell);
          std::uint8_t* px = out + (y * side + x) * 3;
          px[0] = rgb.r;
          px[1] = rgb.g;
          px[2] = rgb.b;
        }
      }
      break;
    }
    case ObservationMode::kMemory:
      break;  // not a stack of windows: MemoryObservation writes it
  }
}

FrameStack::FrameStack(const Config& config)
    : config_(&config),
      frame_size_(config.observation == ObservationMode::kRgb
                      ? config.observation_size()
                      : std::size_t(config.view_side()) * config.view_side()),
      frames_(config.observation == ObservationMode::kRgb ? 1 : config.frames) {}

void FrameStack::reset(const World& world, std::uint8_t* obs) const {
  std::uint8_t* newest = obs + (frames_ - 1) * frame_size_;
  read_window(*config_, world, newest);
  for (int f = 0; f + 1 < frames_; ++f) std::memcpy(obs + f * frame_size_, newest, frame_size_);
}

void FrameStack::push(const World& world, std::uint8_t* obs) const {
  if (frames_ > 1) std::memmove(obs, obs + frame_size_, (frames_ - 1) * frame_size_);
  read_window(*config_, world, obs + (frames_ - 1) * frame_size_);
}

}  // namespace svc::sim
