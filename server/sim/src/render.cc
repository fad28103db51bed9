#include "svc/sim/render.h"

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

namespace svc::sim {
namespace {

void paint(cv::Mat& image, int row, int col, Cell cell) {
  const Rgb rgb = cell_rgb(cell);
  image.at<cv::Vec3b>(row, col) = cv::Vec3b(rgb.r, rgb.g, rgb.b);
}

}  // namespace

int render_height(const Config& config, const World& world) {
  return world.height() * config.cell_px;
}

int render_width(const Config& config, const World& world) {
  return world.width() * config.cell_px + render_height(config, world);
}

Image render(const Config& config, const World& world) {
  const Position robot = world.robot();
  // One pixel a cell first, then scaled by nearest neighbour: cheap even for 1024^2 maps.
  cv::Mat cells(world.height(), world.width(), CV_8UC3);
  for (int r = 0; r < world.height(); ++r)
    for (int c = 0; c < world.width(); ++c) paint(cells, r, c, world.cell(r, c));
  paint(cells, robot.row, robot.col, Cell::kRobot);

  const int side = config.view_side();
  cv::Mat view(side, side, CV_8UC3);
  for (int y = 0; y < side; ++y)
    for (int x = 0; x < side; ++x)
      paint(view, y, x,
            world.cell(robot.row + y - config.view_radius, robot.col + x - config.view_radius));
  paint(view, config.view_radius, config.view_radius, Cell::kRobot);

  const int height = render_height(config, world);
  const int world_width = world.width() * config.cell_px;
  Image image{height, render_width(config, world), {}};
  image.rgb.resize(std::size_t(image.height) * image.width * 3);
  cv::Mat canvas(image.height, image.width, CV_8UC3, image.rgb.data());
  cv::Mat left = canvas(cv::Rect(0, 0, world_width, height));
  cv::Mat right = canvas(cv::Rect(world_width, 0, height, height));
  cv::resize(cells, left, left.size(), 0, 0, cv::INTER_NEAREST);
  cv::resize(view, right, right.size(), 0, 0, cv::INTER_NEAREST);
  return image;
}

std::string encode_png(const Image& image) {
  cv::Mat rgb(image.height, image.width, CV_8UC3, const_cast<std::uint8_t*>(image.rgb.data()));
  cv::Mat bgr;
  cv::cvtColor(rgb, bgr, cv::COLOR_RGB2BGR);
  std::vector<unsigned char> png;
  cv::imencode(".png", bgr, png);
  return std::string(png.begin(), png.end());
}

}  // namespace svc::sim
