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

template <class E>
std::string_view name_of(E value) {
  for (const auto& v : enum_values<E>())
    if (v.value == value) return v.name;
  return "?";
}

// An enum's value by name: svc.proto's without the prefix, in any case, or in full
// ("rooms", "ROOMS", "GENERATOR_ROOMS").
template <class E>
E parse_enum(std::string_view field, std::string_view text) {
  const std::string v = lower(text);
  std::string choices;
  for (const auto& e : enum_values<E>()) {
    const std::string_view n = e.name;
    if (v == n || (v.size() > n.size() && v.ends_with(n) && v[v.size() - n.size() - 1] == '_'))
      return e.value;
    choices += (choices.empty() ? "" : ", ") + std::string(n);
  }
  throw ConfigError(std::string(field), "unknown " + std::string(field) + " '" + std::string(text) +
                                            "' (expected " + choices + ")");
}

}  // namespace

void Config::validate() const {
  if (generator == Generator::kFile && map_data.empty() && map_path.empty())
    throw ConfigError("map_data", "the file generator needs a map (map_data or map_path)");
  // A file map's own size wins over height and width (map_file.cc checks it).
  const bool sized_by_map = generator == Generator::kFile;
#define SVC_SIM_INTEGER(name, default_value, min, max)                                \
  if (!(sized_by_map &&                                                               \
        (std::string_view(#name) == "height" || std::string_view(#name) == "width"))) \
    require_range(#name, name, min, max);
  SVC_V1_CONFIG_INTEGERS(SVC_SIM_INTEGER)
#undef SVC_SIM_INTEGER
#define SVC_SIM_REAL(name, default_value) require_finite(#name, name);
  SVC_V1_CONFIG_REALS(SVC_SIM_REAL)
#undef SVC_SIM_REAL
  if (!(paper_wall_below <= paper_clean_above)) {
    throw ConfigError("paper_wall_below", "must not exceed paper_clean_above");
  }
  if (!(paper_clean_above <= paper_heavy_above)) {
    throw ConfigError("paper_clean_above", "must not exceed paper_heavy_above");
  }
}

void Config::set(std::string_view field, std::string_view value) {
#define SVC_SIM_INTEGER(name, default_value, min, max) \
  if (field == #name) return void(name = parse_int(field, value));
#define SVC_SIM_REAL(name, default_value) \
  if (field == #name) return void(name = parse_double(field, value));
#define SVC_SIM_ENUM(name, type, default_constant) \
  if (field == #name) return void(name = parse_enum<type>(field, value));
#define SVC_SIM_BYTES(name) \
  if (field == #name) return void(name = std::string(value));
  SVC_V1_CONFIG_INTEGERS(SVC_SIM_INTEGER)
  SVC_V1_CONFIG_REALS(SVC_SIM_REAL)
  SVC_V1_CONFIG_ENUMS(SVC_SIM_ENUM)
  SVC_V1_CONFIG_BYTES(SVC_SIM_BYTES)
#undef SVC_SIM_INTEGER
#undef SVC_SIM_REAL
#undef SVC_SIM_ENUM
#undef SVC_SIM_BYTES
  if (field == "map_path") return void(map_path = std::string(value));
  throw ConfigError(std::string(field), "no such configuration field");
}

std::string Config::get(std::string_view field) const {
#define SVC_SIM_INTEGER(name, default_value, min, max) \
  if (field == #name) return std::to_string(name);
#define SVC_SIM_REAL(name, default_value) \
  if (field == #name) return format_double(name);
#define SVC_SIM_ENUM(name, type, default_constant) \
  if (field == #name) return std::string(name_of(name));
#define SVC_SIM_BYTES(name) \
  if (field == #name) return name;
  SVC_V1_CONFIG_INTEGERS(SVC_SIM_INTEGER)
  SVC_V1_CONFIG_REALS(SVC_SIM_REAL)
  SVC_V1_CONFIG_ENUMS(SVC_SIM_ENUM)
  SVC_V1_CONFIG_BYTES(SVC_SIM_BYTES)
#undef SVC_SIM_INTEGER
#undef SVC_SIM_REAL
#undef SVC_SIM_ENUM
#undef SVC_SIM_BYTES
  if (field == "map_path") return map_path;
  throw ConfigError(std::string(field), "no such configuration field");
}

const std::vector<std::string_view>& Config::fields() {
  static const std::vector<std::string_view> names = {
#define SVC_SIM_FIELD(name, ...) #name,
      SVC_V1_CONFIG_INTEGERS(SVC_SIM_FIELD) SVC_V1_CONFIG_REALS(SVC_SIM_FIELD)
          SVC_V1_CONFIG_ENUMS(SVC_SIM_FIELD) SVC_V1_CONFIG_BYTES(SVC_SIM_FIELD)
#undef SVC_SIM_FIELD
              "map_path"};
  return names;
}

std::vector<int> Config::observation_shape() const {
  const int side = view_side();
  if (observation == ObservationMode::kRgb) return {side, side, 3};
  if (observation == ObservationMode::kMemory) return {memory_planes(), side, side};
  return {frames, side, side};
}

int Config::memory_planes() const {
  return SVC_V1_MEMORY_LEVEL_PLANES * memory_levels + SVC_V1_MEMORY_SUMMARY_PLANES +
         (memory_compass ? SVC_V1_MEMORY_COMPASS_PLANES : 0);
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
  return name_of(g);
}
std::string_view to_string(ObservationMode m) {
  return name_of(m);
}
std::string_view to_string(Collision c) {
  return name_of(c);
}

}  // namespace svc::sim
