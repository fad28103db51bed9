#include "svc/sim/render.h"

#include "png_codec.h"

namespace svc::sim {
namespace {

// Unknown cells in the memory panel: a grey none of the world's colours (docs/world.md) is near.
constexpr Rgb kUnknownRgb = {128, 128, 128};

// A picture one pixel a cell, before scaling.
struct Cells {
  int height, width;
  std::vector<Rgb> rgb;
  Rgb& at(int r, int c) { return rgb[std::size_t(r) * width + c]; }
  Rgb at(int r, int c) const { return rgb[std::size_t(r) * width + c]; }
};

// Nearest-neighbour scaling of `from` into the rectangle of `image` at column `x0`, `width`
// wide and the image's height high: source pixel floor(y * from.height / height), in integers
// so that every pixel of a cell is the same.
void paste_scaled(const Cells& from, Image& image, int x0, int width) {
  for (int y = 0; y < image.height; ++y) {
    const int sy = static_cast<int>(std::int64_t(y) * from.height / image.height);
    std::uint8_t* out = image.rgb.data() + (std::size_t(y) * image.width + x0) * 3;
    for (int x = 0; x < width; ++x, out += 3) {
      const Rgb rgb = from.at(sy, static_cast<int>(std::int64_t(x) * from.width / width));
      out[0] = rgb.r, out[1] = rgb.g, out[2] = rgb.b;
    }
  }
}

int world_width_px(const Config& config, const World& world) {
  return world.width() * config.cell_px;
}

}  // namespace

RenderSize render_size(const Config& config, int height, int width) {
  const int height_px = height * config.cell_px, map_width_px = width * config.cell_px;
  const int memory_panel = config.observation == ObservationMode::kMemory ? map_width_px : 0;
  return {height_px, map_width_px + height_px + memory_panel};
}

int render_height(const Config& config, const World& world) {
  return render_size(config, world.height(), world.width()).height;
}

int render_width(const Config& config, const World& world) {
  return render_size(config, world.height(), world.width()).width;
}

Image render(const Config& config, const World& world, const ExploredMap* explored) {
  const Position robot = world.robot();
  // One pixel a cell first, then scaled by nearest neighbour: cheap even for 1024^2 maps.
  Cells cells{world.height(), world.width(), {}};
  cells.rgb.resize(std::size_t(cells.height) * cells.width);
  for (int r = 0; r < world.height(); ++r)
    for (int c = 0; c < world.width(); ++c) cells.at(r, c) = cell_rgb(world.cell(r, c));
  cells.at(robot.row, robot.col) = cell_rgb(Cell::kRobot);

  const int side = config.view_side();
  Cells view{side, side, {}};
  view.rgb.resize(std::size_t(side) * side);
  for (int y = 0; y < side; ++y)
    for (int x = 0; x < side; ++x)
      view.at(y, x) = cell_rgb(
          world.cell(robot.row + y - config.view_radius, robot.col + x - config.view_radius));
  view.at(config.view_radius, config.view_radius) = cell_rgb(Cell::kRobot);

  const RenderSize size = render_size(config, world.height(), world.width());
  const int height = size.height;
  const int world_width = world_width_px(config, world);
  Image image{height, size.width, {}};
  image.rgb.resize(std::size_t(image.height) * image.width * 3);
  paste_scaled(cells, image, 0, world_width);
  paste_scaled(view, image, world_width, height);

  if (config.observation == ObservationMode::kMemory) {
    Cells known{world.height(), world.width(), {}};
    known.rgb.resize(cells.rgb.size());
    for (int r = 0; r < world.height(); ++r) {
      for (int c = 0; c < world.width(); ++c) {
        const Known k = explored ? explored->at(r, c) : Known::kUnknown;
        known.at(r, c) =
            k == Known::kUnknown ? kUnknownRgb : cell_rgb(Cell(static_cast<int>(k) - 1));
      }
    }
    known.at(robot.row, robot.col) = cell_rgb(Cell::kRobot);
    paste_scaled(known, image, world_width + height, world_width);
  }
  return image;
}

std::string encode_png(const Image& image) {
  return encode_rgb_png(image.height, image.width, image.rgb.data());
}

}  // namespace svc::sim
