// A distance field kept through changes equals the same field searched from scratch: by
// hand on a corridor (a target gone, a way cut, a way opened), then after every one of
// thousands of random batches of changes, in every direction between every kind (more than
// the explored map ever does: cells also turn back to UNKNOWN, walls come and go), for each
// of the compass's four role tables.
#include "svc/sim/distance_field.h"

#include <catch2/catch.hpp>
#include <deque>
#include <vector>

#include "svc/sim/random.h"

using namespace svc::sim;
using Role = DistanceField::Role;

namespace {

constexpr Role B = Role::kBlocked, P = Role::kPassable, T = Role::kTarget;

// The compass's tables (compass.cc), kinds in Known's order: UNKNOWN WALL HEAVY DIRT CLEAN
// VISITED.
const DistanceField::Roles kDirtAround = {B, B, B, T, P, P};
const DistanceField::Roles kDirtThrough = {B, B, P, T, P, P};
const DistanceField::Roles kFrontierAround = {T, B, B, P, P, P};
const DistanceField::Roles kFrontierThrough = {T, B, P, P, P, P};

// A grid of kinds with a border of walls, the changes that made it, and the field beside it.
// Around the border, as around the explored map, a ring that stays UNKNOWN.
class Grid {
 public:
  Grid(int height, int width, const DistanceField::Roles& roles)
      : height_(height),
        width_(width),
        stride_(width + 2),
        roles_(roles),
        kinds_(std::size_t(height + 2) * stride_, Known::kUnknown),
        field_(roles) {
    field_.reset(kinds_.size(), stride_);
    for (int row = 0; row < height; ++row)
      for (int col = 0; col < width; ++col)
        if (row == 0 || col == 0 || row == height - 1 || col == width - 1)
          set(row, col, Known::kWall);
    commit();
  }

  void set(int row, int col, Known kind) {
    const std::size_t i = index(row, col);
    if (kinds_[i] == kind) return;
    changes_.push_back({static_cast<std::uint32_t>(i), kinds_[i], kind});
    kinds_[i] = kind;
  }
  // Hands the batch to the field.
  void commit() {
    field_.update(kinds_, changes_);
    changes_.clear();
  }
  bool pending(int row, int col) const {
    for (const ExploredMap::Change& c : changes_)
      if (c.index == index(row, col)) return true;
    return false;
  }

  std::uint32_t distance(int row, int col) const { return field_.distance(index(row, col)); }

  // Breadth-first from every target at once through passable cells.
  std::vector<std::uint32_t> searched() const {
    std::vector<std::uint32_t> d(kinds_.size(), DistanceField::kNone);
    std::deque<std::size_t> queue;
    for (std::size_t i = 0; i < kinds_.size(); ++i) {
      if (roles_[static_cast<int>(kinds_[i])] == T) {
        d[i] = 0;
        queue.push_back(i);
      }
    }
    const std::ptrdiff_t w = stride_;
    while (!queue.empty()) {
      const std::size_t i = queue.front();
      queue.pop_front();
      for (std::ptrdiff_t o : {-w, std::ptrdiff_t(-1), std::ptrdiff_t(1), w}) {
        const std::ptrdiff_t n = std::ptrdiff_t(i) + o;
        if (n < 0 || n >= std::ptrdiff_t(kinds_.size())) continue;
        if (roles_[static_cast<int>(kinds_[n])] != P || d[n] != DistanceField::kNone) continue;
        d[n] = d[i] + 1;
        queue.push_back(std::size_t(n));
      }
    }
    return d;
  }

  // Every cell against the search; the first that differs, as "row,col: got x, want y".
  std::string difference() const {
    const std::vector<std::uint32_t> want = searched();
    for (std::size_t i = 0; i < want.size(); ++i) {
      if (field_.distance(i) != want[i]) {
        return std::to_string(i / stride_ - 1) + "," + std::to_string(i % stride_ - 1) + ": got " +
               std::to_string(field_.distance(i)) + ", want " + std::to_string(want[i]);
      }
    }
    return "";
  }

  int height() const { return height_; }
  int width() const { return width_; }

 private:
  std::size_t index(int row, int col) const { return std::size_t(row + 1) * stride_ + col + 1; }

  int height_, width_, stride_;
  DistanceField::Roles roles_;
  std::vector<Known> kinds_;
  std::vector<ExploredMap::Change> changes_;
  DistanceField field_;
};

}  // namespace

TEST_CASE("a distance field follows a target gone, a way cut and a way opened", "[compass]") {
  // One corridor, row 1, columns 1..8, dirt at both ends.
  Grid g(3, 10, kDirtAround);
  for (int col = 1; col <= 8; ++col) g.set(1, col, Known::kClean);
  g.set(1, 1, Known::kDirt);
  g.set(1, 8, Known::kDirt);
  g.commit();
  CHECK(g.distance(1, 3) == 2);
  CHECK(g.distance(1, 5) == 3);
  CHECK(g.distance(0, 3) == DistanceField::kNone);  // a wall has none

  g.set(1, 1, Known::kVisited);  // the dirt at the left end cleaned: all from the right now
  g.commit();
  CHECK(g.distance(1, 1) == 7);
  CHECK(g.distance(1, 3) == 5);
  CHECK(g.difference() == "");

  g.set(1, 6, Known::kHeavyDirt);  // heavy dirt cuts the corridor: the left has no way
  g.commit();
  CHECK(g.distance(1, 5) == DistanceField::kNone);
  CHECK(g.distance(1, 7) == 1);
  CHECK(g.difference() == "");

  g.set(1, 6, Known::kClean);  // and it is open again
  g.set(1, 2, Known::kDirt);   // with new dirt near the left end
  g.commit();
  CHECK(g.distance(1, 1) == 1);
  CHECK(g.distance(1, 5) == 3);
  CHECK(g.difference() == "");
}

TEST_CASE("a distance field equals a search from scratch after every batch of changes",
          "[compass]") {
  const DistanceField::Roles* tables[] = {&kDirtAround, &kDirtThrough, &kFrontierAround,
                                          &kFrontierThrough};
  Random rng(19);
  int batches = 0;
  for (int t = 0; t < 4; ++t) {
    for (const auto& [height, width] : {std::pair{5, 5}, {9, 14}, {23, 17}, {40, 40}}) {
      Grid g(height, width, *tables[t]);
      // Mostly open floor (some of it dirt), with walls and heavy dirt enough to cut ways:
      // an unknown or wall cell is chosen often enough that long detours come and go.
      const Known palette[] = {Known::kUnknown, Known::kWall,    Known::kHeavyDirt,
                               Known::kDirt,    Known::kDirt,    Known::kClean,
                               Known::kClean,   Known::kVisited, Known::kVisited};
      for (int b = 0; b < 300; ++b, ++batches) {
        // Batches of one cell (a step) to a sixth of the grid (a reset's window).
        const int n =
            1 +
            static_cast<int>(rng.below(rng.below(4) == 0 ? std::uint32_t(height * width / 6) : 3u));
        for (int k = 0; k < n; ++k) {
          const int row = 1 + static_cast<int>(rng.below(std::uint32_t(height - 2)));
          const int col = 1 + static_cast<int>(rng.below(std::uint32_t(width - 2)));
          if (g.pending(row, col)) continue;  // each cell at most once a batch
          g.set(row, col, palette[rng.below(std::size(palette))]);
        }
        g.commit();
        INFO("roles " << t << ", " << height << "x" << width << ", batch " << b);
        REQUIRE(g.difference() == "");
      }
    }
  }
  CHECK(batches == 4 * 4 * 300);
}
