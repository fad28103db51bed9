#include "planner_test_util.h"

#include <algorithm>
#include <deque>
#include <limits>
#include <utility>

#include "svc/sim/random.h"

namespace svc::planner::testing {

using svc::sim::Cell;

namespace {

bool planner_may_enter(Cell c) {
  return c == Cell::kDirt || c == Cell::kClean || c == Cell::kVisited;
}

// The cells reachable from the robot without walls or heavy dirt, as (row, col) pairs.
std::vector<std::pair<int, int>> reachable_cells(const svc::sim::World& world) {
  const int h = world.height(), w = world.width();
  std::vector<char> seen(std::size_t(h) * w, 0);
  const auto start = world.robot();
  std::vector<std::pair<int, int>> out{{start.row, start.col}};
  seen[std::size_t(start.row) * w + start.col] = 1;
  for (std::size_t q = 0; q < out.size(); ++q) {
    auto [r, c] = out[q];
    for (int m = 0; m < svc::sim::kNumMoves; ++m) {
      int nr = r + svc::sim::kActionDRow[m], nc = c + svc::sim::kActionDCol[m];
      if (nr < 0 || nc < 0 || nr >= h || nc >= w) continue;
      char& s = seen[std::size_t(nr) * w + nc];
      if (s || !planner_may_enter(world.cell(nr, nc))) continue;
      s = 1;
      out.emplace_back(nr, nc);
    }
  }
  return out;
}

}  // namespace

EpisodeResult run_episode(svc::sim::Env& env, GreedyPlanner& planner, int reachable_dirt) {
  EpisodeResult result;
  planner.reset();
  const auto start = env.world().robot();
  if (reachable_dirt == 0) result.moves_to_clean_all = 0;
  // Bounded: max_steps truncates every episode.
  while (!env.ended()) {
    const int action = planner.act(env.observation());
    // The planner has just placed itself by the observation of the robot where it is now.
    const auto robot = env.world().robot();
    if (planner.position() != RelativeCell{robot.row - start.row, robot.col - start.col}) {
      result.dead_reckoning_ok = false;
    }
    const auto out = env.step(action);
    result.last_action = action;
    if (result.moves_to_clean_all < 0 && int(env.stats().cleaned) >= reachable_dirt) {
      result.moves_to_clean_all = int(env.stats().steps);
    }
    result.stopped = out.terminated && action == GreedyPlanner::kStop;
    result.truncated = out.truncated;
  }
  result.stats = env.stats();
  return result;
}

int count_reachable_dirt(const svc::sim::World& world) {
  int n = 0;
  for (auto [r, c] : reachable_cells(world)) n += world.cell(r, c) == Cell::kDirt;
  return n;
}

int optimal_moves(const svc::sim::World& world, int max_dirt) {
  const auto cells = reachable_cells(world);
  const int w = world.width();
  std::vector<int> cell_of(std::size_t(world.height()) * w, -1);
  std::vector<int> dirt_bit(cells.size(), -1);
  int dirt = 0;
  for (std::size_t i = 0; i < cells.size(); ++i) {
    auto [r, c] = cells[i];
    cell_of[std::size_t(r) * w + c] = int(i);
    if (world.cell(r, c) == Cell::kDirt) dirt_bit[i] = dirt++;
  }
  if (dirt > max_dirt) return -1;
  const std::uint32_t all = (1u << dirt) - 1u;
  if (all == 0) return 0;
  const std::size_t masks = std::size_t(1) << dirt;
  std::vector<int> dist(cells.size() * masks, -1);
  std::deque<std::pair<int, std::uint32_t>> queue;
  dist[0] = 0;  // cell 0 is the robot's, nothing cleaned
  queue.emplace_back(0, 0u);
  while (!queue.empty()) {
    auto [i, mask] = queue.front();
    queue.pop_front();
    const int d = dist[std::size_t(i) * masks + mask];
    auto [r, c] = cells[i];
    for (int m = 0; m < svc::sim::kNumMoves; ++m) {
      int nr = r + svc::sim::kActionDRow[m], nc = c + svc::sim::kActionDCol[m];
      if (nr < 0 || nc < 0 || nr >= world.height() || nc >= w) continue;
      int j = cell_of[std::size_t(nr) * w + nc];
      if (j < 0) continue;
      std::uint32_t next = dirt_bit[j] >= 0 ? mask | (1u << dirt_bit[j]) : mask;
      if (next == all) return d + 1;
      int& dj = dist[std::size_t(j) * masks + next];
      if (dj >= 0) continue;
      dj = d + 1;
      queue.emplace_back(j, next);
    }
  }
  return -1;  // unreachable: cannot happen, every counted dirt cell was reached
}

svc::sim::Config text_map_config(const std::string& text, svc::sim::Collision collision) {
  svc::sim::Config config;
  config.generator = svc::sim::Generator::kFile;
  config.map_data = text;
  config.collision = collision;
  config.max_steps = 5000;
  return config;
}

std::string random_text_map(int h, int w, int dirt, double wall_p, double heavy_p,
                            std::uint64_t seed) {
  svc::sim::Random rng(seed);
  std::vector<std::string> rows(std::size_t(h), std::string(std::size_t(w), '#'));
  std::vector<std::pair<int, int>> clean;
  for (int r = 1; r + 1 < h; ++r) {
    for (int c = 1; c + 1 < w; ++c) {
      double u = rng.uniform();
      char& cell = rows[std::size_t(r)][std::size_t(c)];
      if (u < wall_p) {
        cell = '#';
      } else if (u < wall_p + heavy_p) {
        cell = 'B';
      } else {
        cell = '.';
        clean.emplace_back(r, c);
      }
    }
  }
  // A partial Fisher-Yates shuffle picks the dirt cells; one more cell is the start.
  const int placed = std::min<int>(dirt + 1, int(clean.size()));
  for (int k = 0; k < placed; ++k) {
    int j = k + int(rng.below(std::uint32_t(clean.size() - k)));
    std::swap(clean[std::size_t(k)], clean[std::size_t(j)]);
    auto [r, c] = clean[std::size_t(k)];
    rows[std::size_t(r)][std::size_t(c)] = k == 0 ? 'R' : 'd';
  }
  if (clean.empty()) rows[1][1] = 'R';
  std::string text;
  for (const auto& row : rows) text += row + "\n";
  return text;
}

}  // namespace svc::planner::testing
