#include "svc/sim/map.h"

#include <algorithm>

#include "svc/sim/error.h"

namespace svc::sim {

int Map::count(Cell kind) const {
  return static_cast<int>(std::count(cells.begin(), cells.end(), kind));
}

Map generate_map(const Config& config, Random& rng) {
  switch (config.generator) {
    case Generator::kPaper:
      return generate_paper(config, rng);
    case Generator::kRooms:
      return generate_rooms(config, rng);
    case Generator::kFile:
      return load_configured_map(config);
  }
  throw ConfigError("generator", "unknown generator");
}

Map load_configured_map(const Config& config) {
  if (!config.map_data.empty()) return parse_map(config.map_data);
  if (!config.map_path.empty()) return load_map_file(config.map_path);
  throw ConfigError("map_data", "the file generator needs a map (map_data or map_path)");
}

}  // namespace svc::sim
