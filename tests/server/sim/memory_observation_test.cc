// The memory observation equals one rebuilt from the sequence of sensor windows: a `cells`
// env with the same seed plays the same actions beside it, and RebuiltMemory recomputes
// every plane and both summaries from scratch after every step. Random episodes over map
// sizes, generators, radii and levels; borders, bumps, STOP and terminating walls; and a
// walk that explores until both summaries are zero, which must mean the job is done.
#include "svc/sim/memory_observation.h"

#include <algorithm>
#include <catch2/catch.hpp>
#include <cstring>
#include <deque>
#include <map>
#include <set>
#include <span>
#include <sstream>

#include "memory_reference.h"
#include "sim_test_util.h"
#include "svc/sim/env.h"
#include "svc/sim/error.h"
#include "svc/sim/vector_env.h"

using namespace svc::sim;
using namespace svc::sim::test;

namespace {

// Where two observations differ first, as plane / row / column, or "" when equal.
std::string first_difference(std::span<const std::uint8_t> got, std::span<const std::uint8_t> want,
                             int side, int levels) {
  if (got.size() != want.size()) return "sizes differ";
  const std::size_t plane = std::size_t(side) * side;
  for (std::size_t i = 0; i < got.size(); ++i) {
    if (got[i] != want[i]) {
      const int p = static_cast<int>(i / plane);
      std::ostringstream s;
      s << "plane " << p << " (";
      if (p < 6 * levels) {
        s << "level " << p / 6 << " " << kKnownNames[p % 6];
      } else if (p < 6 * levels + 2) {
        s << (p == 6 * levels ? "reachable dirt" : "frontier");
      } else {
        const int c = p - 6 * levels - 2;
        s << "compass " << (c < 5 ? "dirt " : "frontier ") << (c % 5 == 4 ? "distance" : "move ")
          << (c % 5 == 4 ? "" : std::to_string(c % 5));
      }
      s << ") row " << i % plane / side << " col " << i % side << ": got " << int(got[i])
        << ", want " << int(want[i]);
      return s.str();
    }
  }
  return "";
}

// A memory env and a cells env (one frame) on the same seed, stepped together; after each
// step the memory observation is checked against the map rebuilt from the cells windows.
class Twin {
 public:
  Twin(Config config, std::uint64_t seed)
      : memory_(with_mode(config, ObservationMode::kMemory), seed),
        cells_(with_mode(config, ObservationMode::kCells), seed) {}

  void reset() {
    memory_.reset();
    cells_.reset();
    const Config& c = memory_.config();
    rebuilt_ = std::make_unique<RebuiltMemory>(c.height, c.width, c.view_radius, c.memory_levels,
                                               c.memory_compass != 0);
    rebuilt_->see(cells_.observation(), cells_.world().robot());
  }

  StepOutcome step(int action) {
    const StepOutcome out = memory_.step(action);
    const StepOutcome twin = cells_.step(action);
    REQUIRE(out.reward == twin.reward);
    rebuilt_->see(cells_.observation(), cells_.world().robot());
    return out;
  }

  // Every byte, and the explored map's own counts.
  void check() const {
    const Position robot = memory_.world().robot();
    REQUIRE(robot == cells_.world().robot());
    const auto want = rebuilt_->observation(robot);
    const std::string diff = first_difference(
        memory_.observation(), want, memory_.config().view_side(), memory_.config().memory_levels);
    INFO("robot at " << robot.row << "," << robot.col << ", step " << memory_.stats().steps);
    REQUIRE(diff == "");
    const RebuiltMemory::Reach reach = rebuilt_->reach(robot);
    REQUIRE(memory_.explored()->reachable_dirt() == std::uint32_t(reach.dirt));
    REQUIRE(memory_.explored()->frontier() == std::uint32_t(reach.frontier));
  }

  Env& memory() { return memory_; }
  const RebuiltMemory& rebuilt() const { return *rebuilt_; }

 private:
  static Config with_mode(Config c, ObservationMode mode) {
    c.observation = mode;
    c.frames = 1;
    return c;
  }

  Env memory_, cells_;
  std::unique_ptr<RebuiltMemory> rebuilt_;
};

// Random runs of one direction (a walk that gets somewhere), now and then a STOP.
int next_action(Random& rng, int& direction, int& left, std::uint32_t stop_one_in) {
  if (stop_one_in && rng.below(stop_one_in) == 0) return kStop;
  if (left-- <= 0) {
    direction = static_cast<int>(rng.below(4));
    left = static_cast<int>(rng.below(8));
  }
  return direction;
}

// Plays `episodes` episodes of at most `steps` steps each, checking after every step.
void check_episodes(const Config& config, std::uint64_t seed, int episodes, int steps,
                    std::uint32_t stop_one_in) {
  Twin twin(config, seed);
  Random rng(seed * 31 + 7);
  int direction = 0, left = 0;
  for (int e = 0; e < episodes; ++e) {
    twin.reset();
    twin.check();
    for (int t = 0; t < steps; ++t) {
      const StepOutcome out = twin.step(next_action(rng, direction, left, stop_one_in));
      twin.check();
      if (out.terminated || out.truncated) break;
    }
  }
}

// Random episodes over map sizes, generators, radii and levels, checked after every step.
struct EpisodeCase {
  int height, width;
  Generator generator;
  int radius, levels;
  Collision collision;
  int episodes, steps;
};

void check_cases(std::span<const EpisodeCase> cases, int compass, std::uint64_t seed,
                 std::uint32_t stop_one_in) {
  for (const EpisodeCase& c : cases) {
    Config config;
    config.height = c.height;
    config.width = c.width;
    config.generator = c.generator;
    config.view_radius = c.radius;
    config.memory_levels = c.levels;
    config.memory_compass = compass;
    config.collision = c.collision;
    INFO(c.height << "x" << c.width << " " << to_string(c.generator) << " radius " << c.radius
                  << " levels " << c.levels << " " << to_string(c.collision) << " compass "
                  << compass);
    check_episodes(config, seed++, c.episodes, c.steps, stop_one_in);
  }
}

}  // namespace

TEST_CASE("memory mode's shape is 6 planes a level and two summaries", "[memory]") {
  Config config;
  config.observation = ObservationMode::kMemory;
  CHECK(config.observation_shape() == std::vector<int>{26, 11, 11});
  config.memory_levels = 1;
  config.view_radius = 2;
  config.frames = 7;  // frames do not apply to memory mode
  CHECK(config.observation_shape() == std::vector<int>{8, 5, 5});
  CHECK(config.observation_high() == 255);
  Env env(config);
  env.reset();
  CHECK(env.observation().size() == 8 * 25);
}

TEST_CASE("memory_levels outside 1..5 is a ConfigError naming the field", "[memory]") {
  for (int levels : {0, 6, -1}) {
    Config config;
    config.observation = ObservationMode::kMemory;
    config.memory_levels = levels;
    try {
      Env env(config);
      FAIL("memory_levels " << levels << " was accepted");
    } catch (const ConfigError& e) {
      CHECK(e.field() == "memory_levels");
      CHECK(std::string(e.what()).find("1..5") != std::string::npos);
    }
  }
  Config c;
  c.set("observation", "memory");
  c.set("memory_levels", "2");
  CHECK(c.observation == ObservationMode::kMemory);
  CHECK(c.get("observation") == "memory");
  CHECK(c.get("memory_levels") == "2");
  CHECK_THROWS_AS(c.set("memory_levels", "two"), ConfigError);
}

TEST_CASE("the default observation keeps no explored map", "[memory]") {
  Env env(Config{}, 1);
  env.reset();
  CHECK(env.explored() == nullptr);
}

TEST_CASE("level 0 is the window one-hot, the summaries are constant planes", "[memory]") {
  Config config = text_map_config(kCorridorMap);
  config.observation = ObservationMode::kMemory;
  config.view_radius = 1;
  config.memory_levels = 1;
  Env env(config);
  env.reset();
  const auto obs = env.observation();
  auto at = [&](int plane, int y, int x) { return int(obs[plane * 9 + y * 3 + x]); };
  // Robot (1,1): the window is rows 0..2, cols 0..2.
  CHECK(at(int(Known::kWall), 0, 0) == 255);
  CHECK(at(int(Known::kVisited), 1, 1) == 255);  // the robot's own cell
  CHECK(at(int(Known::kClean), 1, 2) == 255);
  CHECK(at(int(Known::kWall), 2, 2) == 255);
  CHECK(at(int(Known::kUnknown), 1, 1) == 0);
  for (int y = 0; y < 3; ++y)
    for (int x = 0; x < 3; ++x) {
      int hot = 0;
      for (int k = 0; k < 6; ++k) hot += at(k, y, x) == 255;
      CHECK(hot == 1);
    }
  // No dirt known yet; (1,3) and (3,1) are unknown next to reachable cells.
  for (int i = 0; i < 9; ++i) {
    CHECK(at(6, i / 3, i % 3) == 0);
    CHECK(at(7, i / 3, i % 3) == 2);
  }
}

TEST_CASE("memory equals the map rebuilt from the windows at borders, bumps and ends", "[memory]") {
  Config config = text_map_config(kCorridorMap);
  config.collision = Collision::kBump;
  for (int radius : {1, 2, 5}) {
    for (int levels : {1, 3, 5}) {
      config.view_radius = radius;
      config.memory_levels = levels;
      INFO("radius " << radius << " levels " << levels);
      Twin twin(config, 1);
      twin.reset();
      twin.check();
      // Along the top border and into its walls, down the corridor onto heavy dirt, along the
      // bottom, up the right-hand side.
      for (int a : {kRight, kRight, kRight, kUp,    kDown,  kDown,  kDown,  kDown,
                    kLeft,  kLeft,  kLeft,  kRight, kRight, kRight, kRight, kRight,
                    kUp,    kUp,    kUp,    kUp,    kUp,    kLeft,  kLeft,  kDown}) {
        const std::vector<std::uint8_t> before(twin.memory().observation().begin(),
                                               twin.memory().observation().end());
        const bool bump = twin.memory().world().cell(
                              twin.memory().world().robot().row + kActionDRow[a],
                              twin.memory().world().robot().col + kActionDCol[a]) == Cell::kWall;
        twin.step(a);
        twin.check();
        if (bump) {  // a bump changes nothing the robot knows
          CHECK(std::equal(before.begin(), before.end(), twin.memory().observation().begin()));
        }
      }
      const StepOutcome out = twin.step(kStop);
      CHECK(out.terminated);
      twin.check();
    }
  }
  // A terminating wall: the last observation is the one before it.
  config.collision = Collision::kTerminate;
  config.view_radius = 2;
  Twin twin(config, 1);
  twin.reset();
  twin.step(kRight);
  const StepOutcome out = twin.step(kDown);  // (2,2) is a wall
  CHECK(out.terminated);
  twin.check();
}

TEST_CASE("memory equals the rebuilt map over random episodes", "[memory]") {
  const EpisodeCase cases[] = {
      {8, 8, Generator::kPaper, 5, 4, Collision::kBump, 6, 150},
      {8, 8, Generator::kRooms, 2, 2, Collision::kTerminate, 20, 100},
      {13, 21, Generator::kPaper, 3, 3, Collision::kBump, 4, 300},
      {16, 16, Generator::kRooms, 1, 5, Collision::kBump, 4, 400},
      {30, 17, Generator::kRooms, 4, 1, Collision::kBump, 3, 400},
      {37, 37, Generator::kPaper, 7, 5, Collision::kTerminate, 10, 300},
      {100, 100, Generator::kPaper, 5, 4, Collision::kBump, 2, 500},
      {100, 100, Generator::kRooms, 5, 5, Collision::kBump, 1, 800},
  };
  check_cases(cases, 0, 11, 300);
}

TEST_CASE("memory_compass adds ten planes: the way to the nearest known dirt and frontier",
          "[memory][compass]") {
  Config config = text_map_config(kCorridorMap);
  config.observation = ObservationMode::kMemory;
  config.memory_levels = 2;
  config.memory_compass = 1;
  CHECK(config.observation_shape() == std::vector<int>{6 * 2 + 12, 11, 11});
  Env env(config, 1);
  env.reset();
  // From R at (1,1) the nearest dirt is two moves away, at (1,3) by RIGHT and at (3,1) by
  // DOWN; the whole 8x8 map but its last row and column is in view.
  const auto obs = env.observation();
  auto byte = [&](int plane) { return obs[std::size_t(plane) * 121 + 60]; };
  const int dirt = 6 * 2 + 2;
  CHECK(byte(dirt + kUp) == 0);
  CHECK(byte(dirt + kLeft) == 0);
  CHECK(byte(dirt + kRight) == 255);
  CHECK(byte(dirt + kDown) == 255);
  CHECK(byte(dirt + 4) == 2);
  config.memory_compass = 2;
  CHECK_THROWS_AS(config.validate(), ConfigError);
  try {
    config.validate();
  } catch (const ConfigError& e) {
    CHECK(e.field() == "memory_compass");
  }
}

TEST_CASE("the compass equals shortest paths searched backwards from every target",
          "[memory][compass]") {
  const EpisodeCase cases[] = {
      {8, 8, Generator::kPaper, 5, 3, Collision::kBump, 6, 150},
      {13, 21, Generator::kRooms, 2, 3, Collision::kTerminate, 10, 200},
      {16, 16, Generator::kPaper, 1, 3, Collision::kBump, 4, 400},
      {37, 37, Generator::kRooms, 3, 3, Collision::kBump, 2, 600},
      {64, 64, Generator::kPaper, 5, 3, Collision::kBump, 2, 800},
  };
  check_cases(cases, 1, 101, 400);
}

TEST_CASE("a robot on heavy dirt reads VISITED, and once it leaves heavy dirt again", "[memory]") {
  Config config = text_map_config(
      "########\n"
      "#RB....#\n"
      "#......#\n"
      "#......#\n"
      "#......#\n"
      "#......#\n"
      "#......#\n"
      "########\n");
  config.observation = ObservationMode::kMemory;
  config.view_radius = 1;
  Env env(config);
  env.reset();
  const ExploredMap& map = *env.explored();
  CHECK(map.at(1, 2) == Known::kHeavyDirt);
  env.step(kRight);
  CHECK(map.at(1, 2) == Known::kVisited);
  CHECK(env.world().cell(1, 2) == Cell::kHeavyDirt);
  env.step(kRight);
  CHECK(map.at(1, 2) == Known::kHeavyDirt);
  CHECK(map.at(1, 1) == Known::kVisited);
  CHECK(map.reachable(1, 2));
}

TEST_CASE("exploring until both summaries are zero leaves no reachable dirt", "[memory]") {
  // A walk that uses only what the observation says is known: to the nearest reachable dirt,
  // else to the nearest frontier cell, until the summary planes say nothing is left.
  for (Generator generator : {Generator::kRooms, Generator::kPaper}) {
    for (std::uint64_t seed : {1, 2, 3}) {
      Config config;
      config.height = 16;
      config.width = 20;
      config.generator = generator;
      config.view_radius = 2;
      config.memory_levels = 2;
      config.max_steps = 5000;
      Twin twin(config, seed);
      twin.reset();
      const int plane = 25;
      auto summaries = [&] {
        const auto obs = twin.memory().observation();
        return std::pair<int, int>(obs[12 * plane], obs[13 * plane]);
      };
      int steps = 0;
      while (summaries() != std::pair<int, int>(0, 0)) {
        REQUIRE(++steps < 5000);
        const Position robot = twin.memory().world().robot();
        const RebuiltMemory& m = twin.rebuilt();
        // Breadth-first over known non-wall cells to the nearest target; first move kept.
        const bool want_dirt = summaries().first > 0;
        std::map<std::pair<int, int>, int> first_move;
        std::deque<Position> queue{robot};
        first_move[{robot.row, robot.col}] = -1;
        int action = -1;
        while (!queue.empty() && action < 0) {
          const Position p = queue.front();
          queue.pop_front();
          for (int a = 0; a < 4 && action < 0; ++a) {
            const Position n{p.row + kActionDRow[a], p.col + kActionDCol[a]};
            const Known k = m.at(n.row, n.col);
            const int move = first_move[{p.row, p.col}] < 0 ? a : first_move[{p.row, p.col}];
            if (k == Known::kUnknown) {
              if (!want_dirt) action = move;  // step towards the unknown cell's neighbour
              continue;
            }
            if (k == Known::kWall || first_move.count({n.row, n.col})) continue;
            first_move[{n.row, n.col}] = move;
            if (want_dirt && k == Known::kDirt) action = move;
            queue.push_back(n);
          }
        }
        REQUIRE(action >= 0);
        const StepOutcome out = twin.step(action);
        REQUIRE_FALSE(out.terminated);
        twin.check();
      }
      // Nothing left to find: every cell the robot could reach in the true world is known,
      // and no dirt is left on them.
      const World& world = twin.memory().world();
      std::set<std::pair<int, int>> seen{{world.robot().row, world.robot().col}};
      std::deque<Position> queue{world.robot()};
      int dirt = 0;
      while (!queue.empty()) {
        const Position p = queue.front();
        queue.pop_front();
        CHECK(twin.memory().explored()->at(p.row, p.col) != Known::kUnknown);
        dirt += world.cell(p.row, p.col) == Cell::kDirt;
        for (int a = 0; a < 4; ++a) {
          const Position n{p.row + kActionDRow[a], p.col + kActionDCol[a]};
          if (world.cell(n.row, n.col) != Cell::kWall && seen.insert({n.row, n.col}).second)
            queue.push_back(n);
        }
      }
      CHECK(dirt == 0);
      CHECK(twin.step(kStop).terminated);
      twin.check();
    }
  }
}

TEST_CASE("vector env copies and same-step final observations carry the memory", "[memory]") {
  Config config;
  config.height = 12;
  config.width = 12;
  config.max_steps = 40;
  config.observation = ObservationMode::kMemory;
  config.memory_levels = 3;
  VectorEnv vec(config, 3, 50, Autoreset::kSameStep);
  vec.reset();
  std::vector<std::unique_ptr<Env>> singles;
  for (int i = 0; i < 3; ++i) {
    singles.push_back(std::make_unique<Env>(config, 50 + i));
    singles.back()->reset();
  }
  Random policy(4);
  int finals = 0;
  for (int t = 0; t < 200; ++t) {
    std::vector<std::uint8_t> actions(3);
    for (auto& a : actions) a = static_cast<std::uint8_t>(policy.below(4));
    vec.step(actions);
    const std::vector<int> ended = vec.final_copies();
    for (int i = 0; i < 3; ++i) {
      const StepOutcome out = singles[i]->step(actions[i]);
      const bool end = out.terminated || out.truncated;
      REQUIRE(std::count(ended.begin(), ended.end(), i) == int(end));
      const auto obs = singles[i]->observation();
      if (end) {
        ++finals;
        REQUIRE(std::memcmp(vec.final_observation(i).data(), obs.data(), obs.size()) == 0);
        singles[i]->reset();
      }
      REQUIRE(std::memcmp(vec.observations().data() + i * vec.observation_size(),
                          singles[i]->observation().data(), vec.observation_size()) == 0);
    }
  }
  CHECK(finals > 3);
}
