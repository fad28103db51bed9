// Maps a person drew: a PNG (one pixel a cell, nearest colour of docs/world.md's table, a red
// pixel the start) or a text map (`#` wall, `.` clean, `d` dirt, `B` heavy dirt, `R` start).
// Every way a file can be wrong is a MapError that says where.
#include <cstdint>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "png_codec.h"
#include "svc/sim/error.h"
#include "svc/sim/map.h"

namespace svc::sim {
namespace {

constexpr std::string_view kPngSignature = "\x89PNG\r\n\x1a\n";

// Counted from 1, as a text map's lines and columns are and as an editor shows them.
std::string where(int row, int col) {
  return "row " + std::to_string(row + 1) + ", column " + std::to_string(col + 1);
}

// The checks every map must pass, whatever its format.
void check_map(const Map& map) {
  if (map.height < kMinSide || map.width < kMinSide || map.height > kMaxSide ||
      map.width > kMaxSide) {
    throw MapError("a map must be " + std::to_string(kMinSide) + ".." + std::to_string(kMaxSide) +
                   " cells a side, this one is " + std::to_string(map.height) + " x " +
                   std::to_string(map.width));
  }
  for (int r = 0; r < map.height; ++r) {
    for (int c = 0; c < map.width; ++c) {
      const bool border = r == 0 || c == 0 || r == map.height - 1 || c == map.width - 1;
      if (border && map.at(r, c) != Cell::kWall) {
        throw MapError("the border must be wall, but " + where(r, c) + " is " +
                       std::string(cell_name(map.at(r, c))));
      }
    }
  }
  if (map.count(Cell::kWall) == static_cast<int>(map.cells.size())) {
    throw MapError("the map has no cell the robot can stand on");
  }
  if (map.start && map.at(map.start->row, map.start->col) == Cell::kWall) {
    throw MapError("the start is on a wall");
  }
}

Map parse_text(std::string_view text) {
  std::vector<std::string_view> lines;
  std::size_t pos = 0;
  while (pos < text.size()) {
    std::size_t end = text.find('\n', pos);
    if (end == std::string_view::npos) end = text.size();
    std::string_view line = text.substr(pos, end - pos);
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
    lines.push_back(line);
    pos = end + 1;
  }
  while (!lines.empty() && lines.back().empty()) lines.pop_back();
  if (lines.empty()) throw MapError("the text map is empty");
  const std::size_t width = lines.front().size();
  if (lines.size() > std::size_t(kMaxSide) || width > std::size_t(kMaxSide)) {
    throw MapError("a map must be at most " + std::to_string(kMaxSide) + " cells a side");
  }
  Map map(static_cast<int>(lines.size()), static_cast<int>(width), Cell::kWall);
  for (int r = 0; r < map.height; ++r) {
    const std::string_view line = lines[r];
    if (line.size() != width) {
      throw MapError("line " + std::to_string(r + 1) + " has " + std::to_string(line.size()) +
                     " cells, the first line has " + std::to_string(width) +
                     ": every line must be as long");
    }
    for (int c = 0; c < map.width; ++c) {
      switch (line[c]) {
        case '#':
          map.at(r, c) = Cell::kWall;
          break;
        case '.':
          map.at(r, c) = Cell::kClean;
          break;
        case 'd':
          map.at(r, c) = Cell::kDirt;
          break;
        case 'B':
          map.at(r, c) = Cell::kHeavyDirt;
          break;
        case 'R':
          if (map.start) {
            throw MapError("a second start 'R' at line " + std::to_string(r + 1) + ", column " +
                           std::to_string(c + 1) + ": a map has at most one");
          }
          map.at(r, c) = Cell::kClean;
          map.start = Position{r, c};
          break;
        default: {
          const auto byte = static_cast<unsigned char>(line[c]);
          char hex[8];
          std::snprintf(hex, sizeof hex, "\\x%02X", byte);
          const std::string shown = byte >= 32 && byte < 127 ? std::string(1, line[c]) : hex;
          throw MapError("unknown character '" + shown + "' at line " + std::to_string(r + 1) +
                         ", column " + std::to_string(c + 1) + " (expected # . d B R)");
        }
      }
    }
  }
  return map;
}

Cell nearest_cell(int r, int g, int b) {
  int best = 0;
  long best_d = -1;
  for (int k = 0; k < kNumCellKinds; ++k) {
    const Rgb ref = kCellRgb[k];
    const long d = long(r - ref.r) * (r - ref.r) + long(g - ref.g) * (g - ref.g) +
                   long(b - ref.b) * (b - ref.b);
    if (best_d < 0 || d < best_d) best = k, best_d = d;
  }
  return static_cast<Cell>(best);
}

// The size a PNG claims, from its IHDR chunk, so that a small file claiming a huge image is
// refused before the decoder allocates it.
void check_png_header(std::string_view bytes) {
  if (bytes.size() < 24 || bytes.substr(12, 4) != "IHDR") {
    throw MapError("the PNG cannot be decoded (no IHDR header: truncated or corrupt)");
  }
  auto be32 = [&](std::size_t at) {
    std::uint32_t v = 0;
    for (int i = 0; i < 4; ++i) v = (v << 8) | static_cast<unsigned char>(bytes[at + i]);
    return v;
  };
  const std::uint32_t width = be32(16), height = be32(20);
  if (width < kMinSide || height < kMinSide || width > kMaxSide || height > kMaxSide) {
    throw MapError("a map must be " + std::to_string(kMinSide) + ".." + std::to_string(kMaxSide) +
                   " pixels a side, this PNG is " + std::to_string(height) + " x " +
                   std::to_string(width));
  }
}

Map parse_png(std::string_view bytes) {
  check_png_header(bytes);
  const Image image = decode_rgb_png(bytes);
  Map map(image.height, image.width, Cell::kWall);
  for (int r = 0; r < image.height; ++r) {
    const std::uint8_t* px = image.rgb.data() + std::size_t(r) * image.width * 3;
    for (int c = 0; c < image.width; ++c, px += 3) {
      Cell cell = nearest_cell(px[0], px[1], px[2]);
      if (cell == Cell::kRobot) {
        if (map.start) throw MapError("a second red start pixel at " + where(r, c));
        map.start = Position{r, c};
        cell = Cell::kClean;
      }
      map.at(r, c) = cell;
    }
  }
  return map;
}

}  // namespace

Map parse_map(std::string_view bytes) {
  Map map =
      bytes.substr(0, kPngSignature.size()) == kPngSignature ? parse_png(bytes) : parse_text(bytes);
  check_map(map);
  return map;
}

Map load_map_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw MapError("cannot open map file '" + path + "'");
  std::ostringstream data;
  data << in.rdbuf();
  if (in.bad()) throw MapError("cannot read map file '" + path + "'");
  try {
    return parse_map(data.str());
  } catch (const MapError& e) {
    throw MapError("map file '" + path + "': " + e.what());
  }
}

std::string encode_map_text(const Map& map) {
  std::string out;
  out.reserve(std::size_t(map.height) * (map.width + 1));
  for (int r = 0; r < map.height; ++r) {
    for (int c = 0; c < map.width; ++c) {
      if (map.start && map.start == Position{r, c}) {
        out += 'R';
        continue;
      }
      switch (map.at(r, c)) {
        case Cell::kWall:
          out += '#';
          break;
        case Cell::kDirt:
          out += 'd';
          break;
        case Cell::kHeavyDirt:
          out += 'B';
          break;
        default:
          out += '.';
          break;
      }
    }
    out += '\n';
  }
  return out;
}

std::string encode_map_png(const Map& map) {
  std::vector<std::uint8_t> rgb;
  rgb.reserve(std::size_t(map.height) * map.width * 3);
  for (int r = 0; r < map.height; ++r) {
    for (int c = 0; c < map.width; ++c) {
      const Cell cell = map.start && map.start == Position{r, c} ? Cell::kRobot : map.at(r, c);
      const Rgb color = cell_rgb(cell);
      rgb.insert(rgb.end(), {color.r, color.g, color.b});
    }
  }
  return encode_rgb_png(map.height, map.width, rgb.data());
}

}  // namespace svc::sim
