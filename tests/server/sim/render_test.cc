// The Figure 3 picture: its size, and the colours of cells we know.
#include "svc/sim/render.h"

#include <catch2/catch.hpp>

#include "sim_test_util.h"

using namespace svc::sim;
using namespace svc::sim::test;

namespace {

Rgb pixel(const Image& image, int y, int x) {
  const std::uint8_t* p = image.rgb.data() + (std::size_t(y) * image.width + x) * 3;
  return {p[0], p[1], p[2]};
}

const char* kMap =
    "##########\n"
    "#R.dB....#\n"
    "#........#\n"
    "#........#\n"
    "#........#\n"
    "#........#\n"
    "#........#\n"
    "##########\n";

}  // namespace

TEST_CASE("the render is the world left and the sensor view right", "[render]") {
  Config config = text_map_config(kMap);
  config.cell_px = 4;
  Env env(config);
  env.reset();
  const Image image = render(env.config(), env.world());
  CHECK(image.height == 8 * 4);
  CHECK(image.width == 10 * 4 + 8 * 4);  // the view is a square as high as the world
  REQUIRE(image.rgb.size() == std::size_t(image.height) * image.width * 3);

  auto cell_px = [&](int row, int col) { return pixel(image, row * 4 + 2, col * 4 + 2); };
  CHECK(cell_px(0, 0) == Rgb{0, 0, 0});        // wall
  CHECK(cell_px(1, 1) == Rgb{255, 0, 0});      // robot
  CHECK(cell_px(1, 2) == Rgb{255, 255, 255});  // clean
  CHECK(cell_px(1, 3) == Rgb{0, 255, 0});      // dirt
  CHECK(cell_px(1, 4) == Rgb{0, 0, 255});      // heavy dirt
  env.step(kRight);
  const Image after = render(env.config(), env.world());
  CHECK(pixel(after, 1 * 4 + 2, 1 * 4 + 2) == Rgb{255, 255, 0});  // visited
  CHECK(pixel(after, 1 * 4 + 2, 2 * 4 + 2) == Rgb{255, 0, 0});

  // The view's centre is the robot; its top-left corner lies outside the map: wall.
  const int view_x = 40, view_side = 32;
  CHECK(pixel(image, view_side / 2, view_x + view_side / 2) == Rgb{255, 0, 0});
  CHECK(pixel(image, 0, view_x) == Rgb{0, 0, 0});
}

TEST_CASE("the render encodes as a PNG", "[render]") {
  Env env(text_map_config(kMap));
  env.reset();
  const std::string png = encode_png(render(env.config(), env.world()));
  CHECK(png.substr(0, 8) == std::string("\x89PNG\r\n\x1a\n", 8));
  CHECK(png.size() > 100);
}

TEST_CASE("in memory mode a third panel shows the explored map, unknown grey", "[render]") {
  Config config = text_map_config(kMap);
  config.cell_px = 4;
  config.observation = ObservationMode::kMemory;
  config.view_radius = 1;
  Env env(config);
  env.reset();
  env.step(kRight);
  const Image image = render(env.config(), env.world(), env.explored());
  CHECK(image.height == 8 * 4);
  CHECK(image.width == 10 * 4 + 8 * 4 + 10 * 4);
  const int panel = 10 * 4 + 8 * 4;
  auto memory_px = [&](int row, int col) { return pixel(image, row * 4 + 2, panel + col * 4 + 2); };
  CHECK(memory_px(1, 2) == Rgb{255, 0, 0});      // the robot
  CHECK(memory_px(1, 1) == Rgb{255, 255, 0});    // visited
  CHECK(memory_px(1, 3) == Rgb{0, 255, 0});      // dirt, seen from (1,2)
  CHECK(memory_px(0, 0) == Rgb{0, 0, 0});        // the border, seen
  CHECK(memory_px(1, 4) == Rgb{128, 128, 128});  // heavy dirt, not yet seen: unknown
  CHECK(memory_px(6, 8) == Rgb{128, 128, 128});
  // The world panel still shows the truth there.
  CHECK(pixel(image, 1 * 4 + 2, 4 * 4 + 2) == Rgb{0, 0, 255});
  // Other modes keep the paper's two panels.
  Env gray(text_map_config(kMap));
  gray.reset();
  CHECK(render(gray.config(), gray.world()).width == 10 * 8 + 8 * 8);  // cell_px 8
}

TEST_CASE("the picture's size is known from the map's sides, before any World", "[render]") {
  Config config = text_map_config(kMap);
  config.cell_px = 4;
  for (const ObservationMode mode : {ObservationMode::kGray, ObservationMode::kMemory}) {
    config.observation = mode;
    CAPTURE(to_string(mode));
    const RenderSize size = render_size(config, 8, 10);
    Env env(config);
    env.reset();
    const Image image = render(env.config(), env.world(), env.explored());
    CHECK(size.height == image.height);
    CHECK(size.width == image.width);
    CHECK(render_height(config, env.world()) == image.height);
    CHECK(render_width(config, env.world()) == image.width);
  }
  CHECK(render_size(config, 8, 10).width == 10 * 4 + 8 * 4 + 10 * 4);
}
