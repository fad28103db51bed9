// A PNG map's size read from its header, before anything decodes it: a few KiB of PNG can
// claim 30000 x 30000 pixels, and decoding that would take gigabytes.
#pragma once

#include <cstdint>
#include <optional>
#include <string_view>

namespace svc::daemon {

struct MapSize {
  std::uint32_t height = 0, width = 0;
};

// The size in a PNG's IHDR chunk; nullopt when `bytes` is not a PNG (e.g. a text map, whose
// size its parser bounds as it reads).
std::optional<MapSize> png_size(std::string_view bytes);

// Throws RequestError for a PNG map larger than the simulator allows (INVALID_ARGUMENT) or
// than `max_grid_side` (RESOURCE_EXHAUSTED), field "config.map_data".
void check_map_size(std::string_view map_data, std::uint32_t max_grid_side);

}  // namespace svc::daemon
