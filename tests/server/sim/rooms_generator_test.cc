// Rooms maps: a floor plan whose every non-wall cell the robot can reach from its start.
#include <catch2/catch.hpp>
#include <deque>

#include "svc/sim/env.h"
#include "svc/sim/map.h"

using namespace svc::sim;

namespace {

// Non-wall cells reachable from `from` by the four moves.
int reachable_from(const World& world, Position from) {
  std::vector<char> seen(std::size_t(world.height()) * world.width(), 0);
  std::deque<Position> queue{from};
  seen[from.row * world.width() + from.col] = 1;
  int count = 0;
  while (!queue.empty()) {
    const Position p = queue.front();
    queue.pop_front();
    ++count;
    const int dr[] = {-1, 1, 0, 0}, dc[] = {0, 0, -1, 1};
    for (int k = 0; k < 4; ++k) {
      const Position q{p.row + dr[k], p.col + dc[k]};
      if (world.cell(q.row, q.col) == Cell::kWall) continue;
      char& s = seen[q.row * world.width() + q.col];
      if (!s) s = 1, queue.push_back(q);
    }
  }
  return count;
}

}  // namespace

TEST_CASE("every non-wall cell of a rooms map is reachable from the start", "[map][rooms]") {
  const std::pair<int, int> sizes[] = {{8, 8}, {12, 12}, {20, 33}, {64, 40}, {100, 100}};
  for (auto [h, w] : sizes) {
    Config config;
    config.generator = Generator::kRooms;
    config.height = h;
    config.width = w;
    Env env(config, 1000);
    for (int episode = 0; episode < 25; ++episode) {
      env.reset();
      const World& world = env.world();
      INFO(h << "x" << w << " episode " << episode);
      REQUIRE(reachable_from(world, world.robot()) == int(env.stats().free_cells));
    }
  }
}

TEST_CASE("rooms maps look like a home: walls inside, dirt in patches, spills", "[map][rooms]") {
  Config config;
  config.generator = Generator::kRooms;
  long interior_walls = 0, dirt = 0, heavy = 0, free_cells = 0;
  long dirt_pairs = 0, dirt_neighbours = 0;
  for (std::uint64_t seed = 0; seed < 20; ++seed) {
    Random rng(seed);
    const Map map = generate_rooms(config, rng);
    for (int r = 1; r < map.height - 1; ++r) {
      for (int c = 1; c < map.width - 1; ++c) {
        const Cell cell = map.at(r, c);
        interior_walls += cell == Cell::kWall;
        heavy += cell == Cell::kHeavyDirt;
        free_cells += cell != Cell::kWall;
        if (cell != Cell::kDirt) continue;
        ++dirt;
        const int dr[] = {-1, 1, 0, 0}, dc[] = {0, 0, -1, 1};
        for (int k = 0; k < 4; ++k) {
          const Cell n = map.at(r + dr[k], c + dc[k]);
          if (n == Cell::kWall) continue;
          ++dirt_neighbours;
          dirt_pairs += n == Cell::kDirt;
        }
      }
    }
  }
  const double interior = 20.0 * 98 * 98;
  CHECK(interior_walls / interior > 0.05);  // rooms are divided and furnished
  CHECK(interior_walls / interior < 0.40);  // but most of the floor is floor
  CHECK(heavy > 0);
  const double dirt_share = double(dirt) / free_cells;
  CHECK(dirt_share > 0.05);
  CHECK(dirt_share < 0.6);
  // Clustered: a dirt cell's neighbour is dirty far more often than a random floor cell is.
  CHECK(double(dirt_pairs) / dirt_neighbours > 2 * dirt_share);
}
