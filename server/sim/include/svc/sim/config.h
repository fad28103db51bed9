// The one configuration of an environment. Its fields, their defaults and their ranges are
// svc.proto's EnvConfig (the options default_value, min_value, max_value), generated into
// svc/v1/vocabulary.h: a setting is added or changed there alone. Integers (uint32 on the wire)
// are ints here, enums the simulator's enums of the same values. `validate()` rejects a bad
// configuration with a ConfigError naming the field, so nothing downstream re-checks.
#pragma once

#include <cstddef>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "svc/v1/vocabulary.h"

namespace svc::sim {

// svc.proto's Generator, ObservationMode and Collision, with their numbers (kPaper, kRooms,
// kFile; kGray, kRgb, kCells, kMemory; kTerminate, kBump).
#define SVC_SIM_VALUE(constant, name, number) constant = number,
enum class Generator { SVC_V1_VALUES_Generator(SVC_SIM_VALUE) };
enum class ObservationMode { SVC_V1_VALUES_ObservationMode(SVC_SIM_VALUE) };
enum class Collision { SVC_V1_VALUES_Collision(SVC_SIM_VALUE) };
#undef SVC_SIM_VALUE

// Every value of such an enum with its name in svc.proto, without the prefix and in lower
// case ("rooms", "memory", "bump"): enum_values<Generator>().
template <class E>
struct EnumValue {
  std::string_view name;
  E value;
};
template <class E>
struct EnumValues;
#define SVC_SIM_VALUE(constant, name, number) {name, E::constant},
#define SVC_SIM_VALUES(type)                                                        \
  template <>                                                                       \
  struct EnumValues<type> {                                                         \
    using E = type;                                                                 \
    static constexpr EnumValue<type> all[] = {SVC_V1_VALUES_##type(SVC_SIM_VALUE)}; \
  };
SVC_SIM_VALUES(Generator)
SVC_SIM_VALUES(ObservationMode)
SVC_SIM_VALUES(Collision)
#undef SVC_SIM_VALUES
#undef SVC_SIM_VALUE
template <class E>
constexpr std::span<const EnumValue<E>> enum_values() {
  return EnumValues<E>::all;
}

// An integer setting's name, default and range.
struct IntegerField {
  std::string_view name;
  int default_value, min, max;
};
inline constexpr IntegerField kIntegerFields[] = {
#define SVC_SIM_INTEGER(name, default_value, min, max) {#name, default_value, min, max},
    SVC_V1_CONFIG_INTEGERS(SVC_SIM_INTEGER)
#undef SVC_SIM_INTEGER
};
constexpr const IntegerField& integer_field(std::string_view name) {
  for (const IntegerField& f : kIntegerFields)
    if (f.name == name) return f;
  throw "no such integer field";
}
// A map's side, which a map file must keep too.
inline constexpr int kMinSide = integer_field("height").min;
inline constexpr int kMaxSide = integer_field("height").max;

struct Config {
  // Every field of EnvConfig with its default: height, width, view_radius, frames, max_steps,
  // cell_px, memory_levels, memory_compass; reward_dirt, reward_clean, reward_visited,
  // reward_revisit, reward_visited_min, reward_heavy_dirt, wall_penalty_per_dirt,
  // stop_penalty_per_dirt, bump_penalty, paper_wall_below, paper_clean_above,
  // paper_heavy_above; generator, observation, collision; map_data (docs/world.md says what
  // each does).
#define SVC_SIM_INTEGER(name, default_value, min, max) int name = default_value;
#define SVC_SIM_REAL(name, default_value) double name = default_value;
#define SVC_SIM_ENUM(name, type, default_constant) type name = type::default_constant;
#define SVC_SIM_BYTES(name) std::string name;
  SVC_V1_CONFIG_INTEGERS(SVC_SIM_INTEGER)
  SVC_V1_CONFIG_REALS(SVC_SIM_REAL)
  SVC_V1_CONFIG_ENUMS(SVC_SIM_ENUM)
  SVC_V1_CONFIG_BYTES(SVC_SIM_BYTES)
#undef SVC_SIM_INTEGER
#undef SVC_SIM_REAL
#undef SVC_SIM_ENUM
#undef SVC_SIM_BYTES
  // The file generator's map as a file on this machine, for in-process use (svc-sim-demo);
  // map_data wins over it. Not on the wire: the server reads no paths.
  std::string map_path;

  // Throws ConfigError naming the first invalid field.
  void validate() const;

  // Sets or reads a field by its name, the value as text ("rooms", "bump", "0.5"), for
  // command lines and key=value configuration. Unknown names and bad values are ConfigErrors.
  void set(std::string_view field, std::string_view value);
  std::string get(std::string_view field) const;
  // Every field settable by name: EnvConfig's, in svc.proto's order, then map_path.
  static const std::vector<std::string_view>& fields();

  int view_side() const {
    return 2 * view_radius + 1;
  }
  // Shape of one observation, C order: [frames, side, side], [side, side, 3] or, for memory,
  // [6 memory_levels + 2 (+ 10 with memory_compass), side, side].
  std::vector<int> observation_shape() const;
  std::size_t observation_size() const;
  int observation_high() const;  // the largest Cell for cells, else 255
  // Memory observation: planes of the explored map's levels, summaries and compass.
  int memory_planes() const;
};

// The value's name in svc.proto without its prefix, in lower case ("rooms", "memory", "bump").
std::string_view to_string(Generator g);
std::string_view to_string(ObservationMode m);
std::string_view to_string(Collision c);

}  // namespace svc::sim
