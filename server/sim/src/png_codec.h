// PNG in and out through libpng's simplified API: the simulator needs only 8-bit RGB, and
// libpng is a few hundred kilobytes where OpenCV's codecs pulled a server image's worth of
// dependencies.
#pragma once

#include <cstdint>
#include <string>
#include <string_view>

#include "svc/sim/image.h"

namespace svc::sim {

// Encodes height * width RGB pixels as a PNG file's bytes.
std::string encode_rgb_png(int height, int width, const std::uint8_t* rgb);

// Decodes a PNG to RGB (transparency onto black, palettes and grey expanded). A file that
// cannot be decoded is a MapError. The caller checks the size the header claims first.
Image decode_rgb_png(std::string_view bytes);

}  // namespace svc::sim
