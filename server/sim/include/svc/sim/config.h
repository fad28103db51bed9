// The one configuration of an environment: every number of SPEC.md is a field here, with
// SPEC.md's default. `validate()` rejects a bad configuration with a ConfigError naming
// the field, so nothing downstream needs to re-check.
#pragma once

#include <cstddef>
#include <string>
#include <string_view>
#include <vector>

namespace svc::sim {

enum class Generator { kPaper, kRooms, kFile };
enum class ObservationMode { kGray, kRgb, kCells, kMemory };
enum class Collision { kTerminate, kBump };

inline constexpr int kMinSide = 8;
inline constexpr int kMaxSide = 1024;
inline constexpr int kMaxViewRadius = 32;
inline constexpr int kMaxFrames = 16;
inline constexpr int kMaxCellPx = 64;
inline constexpr int kMaxMemoryLevels = 5;

struct Config {
  // World
  int height = 100;  // cells, kMinSide..kMaxSide; a file map's own size overrides it
  int width = 100;
  Generator generator = Generator::kPaper;
  std::string map_path;  // file generator: a PNG or text map on this machine
  std::string map_data;  // file generator: the bytes of such a file (wins over map_path)
  // paper generator: z ~ N(0,1) per interior cell; z < wall_below is WALL, z > heavy_above
  // HEAVY_DIRT, clean_above < z <= heavy_above CLEAN, the rest DIRT.
  double paper_wall_below = -1.0;
  double paper_clean_above = 1.0;
  double paper_heavy_above = 2.0;

  // Sensor and observation
  int view_radius = 5;  // the window is (2r+1) x (2r+1) cells
  int frames = 4;       // stacked frames, oldest first (not memory: it has no frames)
  ObservationMode observation = ObservationMode::kGray;
  int memory_levels = 4;   // memory observation: scales 3^0 .. 3^(L-1), 1..kMaxMemoryLevels
  int memory_compass = 0;  // memory observation: 1 adds the compass planes (compass.h)

  // Episode
  int max_steps = 20000;  // truncation
  Collision collision = Collision::kTerminate;

  // Rewards
  double reward_dirt = 1.0;
  double reward_clean = -0.2;
  double reward_visited = -0.2;      // entering VISITED: reward_visited + reward_revisit *
  double reward_revisit = -0.1;      //   earlier visits of that cell,
  double reward_visited_min = -1.0;  //   but never below reward_visited_min
  double reward_heavy_dirt = -1.0;
  double wall_penalty_per_dirt = -1.0;  // x dirt cells left, when a wall ends the episode
  double stop_penalty_per_dirt = -1.0;  // x dirt cells left, on STOP
  double bump_penalty = -1.0;           // collision: bump

  // Render
  int cell_px = 8;

  // Throws ConfigError naming the first invalid field.
  void validate() const;

  // Sets or reads a field by its name, the value as text ("rooms", "bump", "0.5"), for
  // command lines and key=value configuration. Unknown names and bad values are ConfigErrors.
  void set(std::string_view field, std::string_view value);
  std::string get(std::string_view field) const;

  struct FieldInfo {
    std::string_view name;
    std::string_view help;
  };
  // Every field settable by name, in declaration order.
  static const std::vector<FieldInfo>& fields();

  int view_side() const { return 2 * view_radius + 1; }
  // Shape of one observation, C order: [frames, side, side], [side, side, 3] or, for memory,
  // [6 memory_levels + 2 (+ 10 with memory_compass), side, side].
  std::vector<int> observation_shape() const;
  std::size_t observation_size() const;
  int observation_high() const;  // the largest Cell for cells, else 255
  // Memory observation: planes of the explored map's levels, summaries and compass.
  int memory_planes() const;
};

std::string_view to_string(Generator g);
std::string_view to_string(ObservationMode m);
std::string_view to_string(Collision c);
Generator parse_generator(std::string_view s);          // throws ConfigError("generator")
ObservationMode parse_observation(std::string_view s);  // throws ConfigError("observation")
Collision parse_collision(std::string_view s);          // throws ConfigError("collision")

}  // namespace svc::sim
