// A picture as 8-bit RGB pixels: what render() draws and a PNG map file decodes to.
#pragma once

#include <cstdint>
#include <vector>

namespace svc::sim {

struct Image {
  int height = 0;
  int width = 0;
  std::vector<std::uint8_t> rgb;  // height * width * 3, row-major
};

}  // namespace svc::sim
