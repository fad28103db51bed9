#include "svc/daemon/map_size_guard.h"

#include <string>

#include "svc/daemon/request_error.h"
#include "svc/sim/config.h"

namespace svc::daemon {
namespace {

std::uint32_t big_endian_u32(std::string_view b, std::size_t at) {
  return std::uint32_t(static_cast<unsigned char>(b[at])) << 24 |
         std::uint32_t(static_cast<unsigned char>(b[at + 1])) << 16 |
         std::uint32_t(static_cast<unsigned char>(b[at + 2])) << 8 |
         std::uint32_t(static_cast<unsigned char>(b[at + 3]));
}

}  // namespace

std::optional<MapSize> png_size(std::string_view bytes) {
  // Signature (8 bytes), then the IHDR chunk: length (4), "IHDR", width (4), height (4).
  static constexpr std::string_view kSignature("\x89PNG\r\n\x1a\n", 8);
  if (bytes.size() < 24 || bytes.substr(0, 8) != kSignature || bytes.substr(12, 4) != "IHDR") {
    return std::nullopt;
  }
  return MapSize{big_endian_u32(bytes, 20), big_endian_u32(bytes, 16)};
}

void check_map_size(std::string_view map_data, std::uint32_t max_grid_side) {
  const auto size = png_size(map_data);
  if (!size) return;
  const std::string dims = std::to_string(size->height) + " x " + std::to_string(size->width);
  constexpr auto kMax = static_cast<std::uint32_t>(sim::kMaxSide);
  if (size->height > kMax || size->width > kMax) {
    throw RequestError(v1::Error::INVALID_ARGUMENT, "config.map_data",
                       "the PNG map is " + dims + " pixels; a map is at most " +
                           std::to_string(kMax) + " cells a side, one pixel a cell");
  }
  if (size->height > max_grid_side || size->width > max_grid_side) {
    throw RequestError(v1::Error::RESOURCE_EXHAUSTED, "config.map_data",
                       "the PNG map is " + dims + " pixels, over this server's limit of " +
                           std::to_string(max_grid_side) + " cells a side");
  }
}

}  // namespace svc::daemon
