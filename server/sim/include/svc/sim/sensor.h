// The robot's sensor: the (2r+1)^2 window centred on it, outside the map read as wall, the
// robot drawn at the centre. An observation stacks the last `frames` windows, oldest first.
#pragma once

#include <cstdint>

#include "svc/sim/config.h"
#include "svc/sim/world.h"

namespace svc::sim {

// Writes the current window in the configuration's observation mode's per-frame encoding
// (grey levels, cell kinds, or RGB) to `out` (observation_size() / frames bytes, or the
// whole RGB frame).
void read_window(const Config& config, const World& world, std::uint8_t* out);

// Keeps the stacked observation in a caller-owned buffer of Config::observation_size().
class FrameStack {
 public:
  explicit FrameStack(const Config& config);
  // Every frame becomes the current view (the start of an episode).
  void reset(const World& world, std::uint8_t* obs) const;
  // The oldest frame drops out; the current view becomes the newest.
  void push(const World& world, std::uint8_t* obs) const;

 private:
  const Config* config_;
  std::size_t frame_size_;
  int frames_;
};

}  // namespace svc::sim
