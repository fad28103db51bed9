#include "svc/sim/config.h"

#include <cctype>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <functional>
#include <string>

#include "svc/sim/cell.h"
#include "svc/sim/error.h"

namespace svc::sim {
namespace {

std::string lower(std::string_view s) {
  std::string out(s);
  for (char& c : out) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return out;
}

void require_range(std::string_view field, long long value, long long lo, long long hi) {
  if (value < lo || value > hi) {
    throw ConfigError(std::string(field), "must be in " + std::to_string(lo) + ".." +
                                              std::to_string(hi) + ", got " +
                                              std::to_string(value));
  }
}

void require_finite(std::string_view field, double value) {
  if (!std::isfinite(value)) throw ConfigError(std::string(field), "must be a finite number");
}

int parse_int(std::string_view field, std::string_view text) {
  long long v = 0;
  auto [p, ec] = std::from_chars(text.data(), text.data() + text.size(), v);
  if (ec != std::errc() || p != text.data() + text.size() || v < INT32_MIN || v > INT32_MAX) {
    throw ConfigError(std::string(field), "expects an integer, got '" + std::string(text) + "'");
  }
  return static_cast<int>(v);
}

double parse_double(std::string_view field, std::string_view text) {
  std::string s(text);
  char* end = nullptr;
  double v = std::strtod(s.c_str(), &end);
  if (s.empty() || end != s.c_str() + s.size()) {
    throw ConfigError(std::string(field), "expects a number, got '" + s + "'");
  }
  return v;
}

std::string format_double(double v) {
  char buf[32];
  auto [p, ec] = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, p);
}

// One row per settable field: how to set it from text and read it back as text.
struct Field {
  Config::FieldInfo info;
  std::function<void(Config&, std::string_view)> set;
  std::function<std::string(const Config&)> get;
};

template <auto Member>
Field int_field(std::string_view name, std::string_view help) {
  return {{name, help},
          [name](Config& c, std::string_view v) { c.*Member = parse_int(name, v); },
          [](const Config& c) { return std::to_string(c.*Member); }};
}

template <auto Member>
Field double_field(std::string_view name, std::string_view help) {
  return {{name, help},
          [name](Config& c, std::string_view v) { c.*Member = parse_double(name, v); },
          [](const Config& c) { return format_double(c.*Member); }};
}

const std::vector<Field>& field_table() {
  static const std::vector<Field> table = {
      int_field<&Config::height>("height", "cells, 8..1024 (a file map's size wins)"),
      int_field<&Config::width>("width", "cells, 8..1024 (a file map's size wins)"),
      {{"generator", "paper, rooms or file"},
       [](Config& c, std::string_view v) { c.generator = parse_generator(v); },
       [](const Config& c) { return std::string(to_string(c.generator)); }},
      {{"map_path", "file generator: PNG or text map path"},
       [](Config& c, std::string_view v) { c.map_path = std::string(v); },
       [](const Config& c) { return c.map_path; }},
      double_field<&Config::paper_wall_below>("paper_wall_below", "paper: z below is WALL"),
      double_field<&Config::paper_clean_above>("paper_clean_above", "paper: z above is CLEAN"),
      double_field<&Config::paper_heavy_above>("paper_heavy_above", "paper: z above is HEAVY"),
      int_field<&Config::view_radius>("view_radius", "sensor cells each way, 1..32"),
      int_field<&Config::frames>("frames", "stacked frames, 1..16"),
      {{"observation", "gray, rgb, cells or memory"},
       [](Config& c, std::string_view v) { c.observation = parse_observation(v); },
       [](const Config& c) { return std::string(to_string(c.observation)); }},
      int_field<&Config::memory_levels>("memory_levels", "memory observation: scales, 1..5"),
      int_field<&Config::memory_compass>("memory_compass",
                                         "memory observation: 1 adds the compass planes"),
      int_field<&Config::max_steps>("max_steps", "steps before truncation, >= 1"),
      {{"collision", "terminate or bump"},
       [](Config& c, std::string_view v) { c.collision = parse_collision(v); },
       [](const Config& c) { return std::string(to_string(c.collision)); }},
      double_field<&Config::reward_dirt>("reward_dirt", "entering DIRT"),
      double_field<&Config::reward_clean>("reward_clean", "entering CLEAN"),
      double_field<&Config::reward_visited>("reward_visited", "entering VISITED"),
      double_field<&Config::reward_revisit>("reward_revisit", "extra per earlier visit"),
      double_field<&Config::reward_visited_min>("reward_visited_min", "VISITED penalty floor"),
      double_field<&Config::reward_heavy_dirt>("reward_heavy_dirt", "entering HEAVY_DIRT"),
      double_field<&Config::wall_penalty_per_dirt>("wall_penalty_per_dirt",
                                                   "x dirt left on a terminating collision"),
      double_field<&Config::stop_penalty_per_dirt>("stop_penalty_per_dirt", "x dirt left on STOP"),
      double_field<&Config::bump_penalty>("bump_penalty", "a wall bump (collision: bump)"),
      int_field<&Config::cell_px>("cell_px", "render pixels per cell, 1..64"),
  };
  return table;
}

const Field& find_field(std::string_view name) {
  for (const Field& f : field_table()) {
    if (f.info.name == name) return f;
  }
  throw ConfigError(std::string(name), "no such configuration field");
}

}  // namespace

void Config::validate() const {
  if (generator != Generator::kFile) {
    require_range("height", height, kMinSide, kMaxSide);
    require_range("width", width, kMinSide, kMaxSide);
  } else if (map_data.empty() && map_path.empty()) {
    throw ConfigError("map_data", "the file generator needs a map (map_data or map_path)");
  }
  require_range("view_radius", view_radius, 1, kMaxViewRadius);
  require_range("frames", frames, 1, kMaxFrames);
  require_range("memory_levels", memory_levels, 1, kMaxMemoryLevels);
  require_range("memory_compass", memory_compass, 0, 1);
  require_range("max_steps", max_steps, 1, INT32_MAX);
  require_range("cell_px", cell_px, 1, kMaxCellPx);
  const std::pair<std::string_view, double> reals[] = {
      {"paper_wall_below", paper_wall_below},
      {"paper_clean_above", paper_clean_above},
      {"paper_heavy_above", paper_heavy_above},
      {"reward_dirt", reward_dirt},
      {"reward_clean", reward_clean},
      {"reward_visited", reward_visited},
      {"reward_revisit", reward_revisit},
      {"reward_visited_min", reward_visited_min},
      {"reward_heavy_dirt", reward_heavy_dirt},
      {"wall_penalty_per_dirt", wall_penalty_per_dirt},
      {"stop_penalty_per_dirt", stop_penalty_per_dirt},
      {"bump_penalty", bump_penalty},
  };
  for (auto [name, value] : reals) require_finite(name, value);
  if (!(paper_wall_below <= paper_clean_above)) {
    throw ConfigError("paper_wall_below", "must not exceed paper_clean_above");
  }
  if (!(paper_clean_above <= paper_heavy_above)) {
    throw ConfigError("paper_clean_above", "must not exceed paper_heavy_above");
  }
}

void Config::set(std::string_view field, std::string_view value) {
  find_field(field).set(*this, value);
}

std::string Config::get(std::string_view field) const {
  return find_field(field).get(*this);
}

const std::vector<Config::FieldInfo>& Config::fields() {
  static const std::vector<FieldInfo> infos = [] {
    std::vector<FieldInfo> v;
    for (const Field& f : field_table()) v.push_back(f.info);
    return v;
  }();
  return infos;
}

std::vector<int> Config::observation_shape() const {
  const int side = view_side();
  if (observation == ObservationMode::kRgb) return {side, side, 3};
  if (observation == ObservationMode::kMemory) return {memory_planes(), side, side};
  return {frames, side, side};
}

int Config::memory_planes() const {
  return 6 * memory_levels + 2 + (memory_compass ? 10 : 0);
}

std::size_t Config::observation_size() const {
  std::size_t n = 1;
  for (int d : observation_shape()) n *= static_cast<std::size_t>(d);
  return n;
}

int Config::observation_high() const {
  return observation == ObservationMode::kCells ? static_cast<int>(Cell::kRobot) : 255;
}

std::string_view to_string(Generator g) {
  switch (g) {
    case Generator::kPaper:
      return "paper";
    case Generator::kRooms:
      return "rooms";
    case Generator::kFile:
      return "file";
  }
  return "?";
}

std::string_view to_string(ObservationMode m) {
  switch (m) {
    case ObservationMode::kGray:
      return "gray";
    case ObservationMode::kRgb:
      return "rgb";
    case ObservationMode::kCells:
      return "cells";
    case ObservationMode::kMemory:
      return "memory";
  }
  return "?";
}

std::string_view to_string(Collision c) {
  return c == Collision::kBump ? "bump" : "terminate";
}

Generator parse_generator(std::string_view s) {
  const std::string v = lower(s);
  if (v == "paper") return Generator::kPaper;
  if (v == "rooms") return Generator::kRooms;
  if (v == "file") return Generator::kFile;
  throw ConfigError("generator",
                    "unknown generator '" + std::string(s) + "' (expected paper, rooms or file)");
}

ObservationMode parse_observation(std::string_view s) {
  const std::string v = lower(s);
  if (v == "gray" || v == "grey") return ObservationMode::kGray;
  if (v == "rgb") return ObservationMode::kRgb;
  if (v == "cells") return ObservationMode::kCells;
  if (v == "memory") return ObservationMode::kMemory;
  throw ConfigError("observation", "unknown observation mode '" + std::string(s) +
                                       "' (expected gray, rgb, cells or memory)");
}

Collision parse_collision(std::string_view s) {
  const std::string v = lower(s);
  if (v == "terminate") return Collision::kTerminate;
  if (v == "bump") return Collision::kBump;
  throw ConfigError("collision",
                    "unknown collision mode '" + std::string(s) + "' (expected terminate or bump)");
}

}  // namespace svc::sim
