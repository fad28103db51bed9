// The paper's Figure 3 picture: the world on the left (each cell cell_px pixels, the robot
// red), the sensor's view on the right, scaled to the same height.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "svc/sim/config.h"
#include "svc/sim/world.h"

namespace svc::sim {

struct Image {
  int height = 0;
  int width = 0;
  std::vector<std::uint8_t> rgb;  // height * width * 3, row-major
};

// Size of the picture: height * cell_px high; world width * cell_px plus a square sensor
// view of the same height wide.
int render_height(const Config& config, const World& world);
int render_width(const Config& config, const World& world);

Image render(const Config& config, const World& world);
std::string encode_png(const Image& image);

}  // namespace svc::sim
