// A floor plan a person would recognise: the interior is split into rooms by walls with
// door gaps (binary space partition), rooms get furniture as solid blocks, dirt lies in a few
// patches over a lightly dirty background (some parts of a home are dirtier than others, the
// paper's point), and a few small heavy-dirt spills. Whatever furniture cut off is walled in,
// so every non-wall cell is reachable from every other, and so from the start.
#include <algorithm>
#include <cstdint>
#include <deque>
#include <vector>

#include "svc/sim/map.h"

namespace svc::sim {
namespace {

struct Rect {
  int r0, c0, r1, c1;  // inclusive interior bounds
  int rows() const { return r1 - r0 + 1; }
  int cols() const { return c1 - c0 + 1; }
};

class FloorPlan {
 public:
  FloorPlan(Map& map, Random& rng) : map_(map), rng_(rng), door_(map.cells.size(), 0) {
    min_room_ = std::max(3, std::min(map.height, map.width) / 10);
  }

  void split(const Rect& room, int depth) {
    const bool can_split_rows = room.rows() >= 2 * min_room_ + 1;
    const bool can_split_cols = room.cols() >= 2 * min_room_ + 1;
    const bool big = room.rows() * room.cols() > 6 * min_room_ * min_room_;
    if ((!can_split_rows && !can_split_cols) || (!big && depth > 1 && rng_.below(3) == 0)) {
      rooms_.push_back(room);
      return;
    }
    bool across_rows = can_split_rows && (!can_split_cols || room.rows() > room.cols() ||
                                          (room.rows() == room.cols() && rng_.below(2) == 0));
    if (across_rows) {
      const int wall = rng_.between(room.r0 + min_room_, room.r1 - min_room_);
      draw_wall(wall, room.c0, wall, room.c1);
      split({room.r0, room.c0, wall - 1, room.c1}, depth + 1);
      split({wall + 1, room.c0, room.r1, room.c1}, depth + 1);
    } else {
      const int wall = rng_.between(room.c0 + min_room_, room.c1 - min_room_);
      draw_wall(room.r0, wall, room.r1, wall);
      split({room.r0, room.c0, room.r1, wall - 1}, depth + 1);
      split({room.r0, wall + 1, room.r1, room.c1}, depth + 1);
    }
  }

  // Solid blocks kept one cell off the room's walls, so that corridors stay around them.
  void furnish() {
    for (const Rect& room : rooms_) {
      if (room.rows() < 5 || room.cols() < 5) continue;
      const int pieces = rng_.between(0, 1 + room.rows() * room.cols() / 60);
      for (int i = 0; i < pieces; ++i) {
        const int h = rng_.between(1, std::min(3, room.rows() - 4));
        const int w = rng_.between(1, std::min(4, room.cols() - 4));
        const int r = rng_.between(room.r0 + 2, room.r1 - 1 - h);
        const int c = rng_.between(room.c0 + 2, room.c1 - 1 - w);
        if (r < room.r0 + 2 || c < room.c0 + 2) continue;
        for (int y = r; y < r + h; ++y)
          for (int x = c; x < c + w; ++x) map_.at(y, x) = Cell::kWall;
      }
    }
  }

 private:
  void draw_wall(int r0, int c0, int r1, int c1) {
    const int length = std::max(r1 - r0, c1 - c0) + 1;
    const int door_width = std::min(length - 1, rng_.between(1, 2 + length / 12));
    const int door_at = rng_.between(0, length - door_width);
    for (int i = 0; i < length; ++i) {
      const int r = r0 == r1 ? r0 : r0 + i;
      const int c = c0 == c1 ? c0 : c0 + i;
      const std::size_t index = std::size_t(r) * map_.width + c;
      // A wall that would close a door of an earlier wall leaves that end open.
      const bool touches_door = door_near(r, c);
      if (i >= door_at && i < door_at + door_width) {
        door_[index] = 1;
      } else if (!touches_door) {
        map_.cells[index] = Cell::kWall;
      }
    }
  }

  bool door_near(int r, int c) const {
    const int dr[] = {-1, 1, 0, 0}, dc[] = {0, 0, -1, 1};
    for (int k = 0; k < 4; ++k) {
      const int y = r + dr[k], x = c + dc[k];
      if (map_.inside(y, x) && door_[std::size_t(y) * map_.width + x]) return true;
    }
    return false;
  }

  Map& map_;
  Random& rng_;
  std::vector<std::uint8_t> door_;
  std::vector<Rect> rooms_;
  int min_room_;
};

void scatter_dirt(Map& map, Random& rng) {
  const int interior = (map.height - 2) * (map.width - 2);
  const std::uint32_t background = probability_threshold(0.04);
  for (Cell& cell : map.cells) {
    if (cell == Cell::kClean && rng.chance(background)) cell = Cell::kDirt;
  }
  const int patches = std::max(2, interior / 450);
  const int max_radius = std::max(2, std::min(map.height, map.width) / 9);
  for (int p = 0; p < patches; ++p) {
    const int cr = rng.between(1, map.height - 2), cc = rng.between(1, map.width - 2);
    const int radius = rng.between(2, max_radius);
    for (int r = cr - radius; r <= cr + radius; ++r) {
      for (int c = cc - radius; c <= cc + radius; ++c) {
        if (!map.inside(r, c) || map.at(r, c) != Cell::kClean) continue;
        const int d2 = (r - cr) * (r - cr) + (c - cc) * (c - cc);
        if (d2 > radius * radius) continue;
        // Denser at the centre of the patch, thinning towards its edge.
        const double p_dirt = 0.95 - 0.5 * double(d2) / double(radius * radius);
        if (rng.chance(probability_threshold(p_dirt))) map.at(r, c) = Cell::kDirt;
      }
    }
  }
  const int spills = std::max(1, interior / 1500);
  for (int s = 0; s < spills; ++s) {
    int r = rng.between(1, map.height - 2), c = rng.between(1, map.width - 2);
    const int size = rng.between(1, 4);
    for (int k = 0; k < size; ++k) {
      if (map.at(r, c) != Cell::kWall) map.at(r, c) = Cell::kHeavyDirt;
      const int dir = static_cast<int>(rng.below(4));
      const int nr = r + (dir == 0) - (dir == 1), nc = c + (dir == 2) - (dir == 3);
      if (nr > 0 && nc > 0 && nr < map.height - 1 && nc < map.width - 1) r = nr, c = nc;
    }
  }
}

// Keeps the largest 4-connected region of non-wall cells; walls in the rest.
void keep_largest_region(Map& map) {
  std::vector<int> region(map.cells.size(), -1);
  std::vector<int> sizes;
  std::deque<std::size_t> queue;
  const int w = map.width;
  for (std::size_t start = 0; start < map.cells.size(); ++start) {
    if (map.cells[start] == Cell::kWall || region[start] >= 0) continue;
    const int id = static_cast<int>(sizes.size());
    sizes.push_back(0);
    region[start] = id;
    queue.push_back(start);
    while (!queue.empty()) {
      const std::size_t i = queue.front();
      queue.pop_front();
      ++sizes[id];
      const std::size_t next[] = {i - w, i + w, i - 1, i + 1};
      for (std::size_t j : next) {
        if (map.cells[j] != Cell::kWall && region[j] < 0) {
          region[j] = id;
          queue.push_back(j);
        }
      }
    }
  }
  if (sizes.empty()) return;
  const int keep = static_cast<int>(std::max_element(sizes.begin(), sizes.end()) - sizes.begin());
  for (std::size_t i = 0; i < map.cells.size(); ++i) {
    if (map.cells[i] != Cell::kWall && region[i] != keep) map.cells[i] = Cell::kWall;
  }
}

}  // namespace

Map generate_rooms(const Config& config, Random& rng) {
  Map map(config.height, config.width, Cell::kWall);
  for (int r = 1; r + 1 < map.height; ++r)
    for (int c = 1; c + 1 < map.width; ++c) map.at(r, c) = Cell::kClean;
  FloorPlan plan(map, rng);
  plan.split({1, 1, map.height - 2, map.width - 2}, 0);
  plan.furnish();
  scatter_dirt(map, rng);
  keep_largest_region(map);
  return map;
}

}  // namespace svc::sim
