// The paper's Figure 3 picture: the world on the left (each cell cell_px pixels, the robot
// red), the sensor's view on the right, scaled to the same height. In memory mode a third
// panel, right of the view, is the robot's explored map: what it has seen in the cells'
// colours, the robot red, unknown cells grey.
#pragma once

#include <string>

#include "svc/sim/config.h"
#include "svc/sim/explored_map.h"
#include "svc/sim/image.h"
#include "svc/sim/world.h"

namespace svc::sim {

// Size of the picture of a height x width map, in pixels: height * cell_px high; width *
// cell_px plus a square sensor view of the same height wide, plus width * cell_px again in
// memory mode. From the map's sides alone, so that it is known before there is a World.
struct RenderSize {
  int height, width;
};
RenderSize render_size(const Config& config, int height, int width);
int render_height(const Config& config, const World& world);
int render_width(const Config& config, const World& world);

// `explored` is the Env's (Env::explored()), for the memory panel; without it that panel is
// all unknown.
Image render(const Config& config, const World& world, const ExploredMap* explored = nullptr);
std::string encode_png(const Image& image);

}  // namespace svc::sim
