// A map: the cells of a world before the robot moves, and where it starts if the map says.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "svc/sim/cell.h"
#include "svc/sim/config.h"
#include "svc/sim/random.h"

namespace svc::sim {

struct Position {
  int row = 0;
  int col = 0;
  friend bool operator==(Position, Position) = default;
};

struct Map {
  int height = 0;
  int width = 0;
  std::vector<Cell> cells;        // row-major, height * width; never kRobot
  std::optional<Position> start;  // fixed by a file map's red pixel or 'R'

  Map() = default;
  Map(int h, int w, Cell fill) : height(h), width(w), cells(std::size_t(h) * w, fill) {}
  Cell& at(int r, int c) { return cells[std::size_t(r) * width + c]; }
  Cell at(int r, int c) const { return cells[std::size_t(r) * width + c]; }
  bool inside(int r, int c) const { return r >= 0 && c >= 0 && r < height && c < width; }
  int count(Cell kind) const;
};

// Draws a map with the configuration's generator. Deterministic in (config, rng state).
// For Generator::kFile it returns the configured file's map (see load_configured_map).
Map generate_map(const Config& config, Random& rng);

// The generators, one per file of src/.
Map generate_paper(const Config& config, Random& rng);
Map generate_rooms(const Config& config, Random& rng);

// Reads a map from the bytes of a PNG (sniffed by its signature) or of a text map.
// Throws MapError saying what is wrong and where (line and column, or pixel).
Map parse_map(std::string_view bytes);
// Reads a map file; an unreadable file is a MapError naming the path.
Map load_map_file(const std::string& path);
// The map of a file-generator configuration (map_data, else map_path).
Map load_configured_map(const Config& config);

// Writes a map in the text format, or as PNG bytes (one pixel a cell, the start red).
std::string encode_map_text(const Map& map);
std::string encode_map_png(const Map& map);

}  // namespace svc::sim
