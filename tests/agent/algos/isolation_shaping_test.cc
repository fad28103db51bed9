// The lone-dirt potential's change, hand-counted on small windows: only a move onto dirt
// changes it, by +1 for each dirt neighbour it leaves without dirt beside it and -1 when the
// cell entered was lone itself; the same in grey frames and in the memory observation.
#include "svc/agent/isolation_shaping.h"

#include <catch2/catch.hpp>
#include <string>
#include <vector>

#include "svc/v1/vocabulary.h"

using namespace svc::agent;

namespace {

constexpr int kSide = 11, kCells = kSide * kSide, kCentre = kSide / 2;
constexpr int kUp = 0, kLeft = 1, kRight = 2, kDown = 3, kStop = 4;

// A window drawn as rows of text around the robot (R, at the centre): '#' wall, 'd' dirt,
// '.' clean, 'B' heavy dirt; the rest of the 11 x 11 window is clean.
struct Window {
  std::vector<std::string> rows;  // an odd square, centred on R
  char at(int row, int col) const {
    const int half = static_cast<int>(rows.size()) / 2;
    const int r = row - kCentre + half, c = col - kCentre + half;
    if (r < 0 || c < 0 || r >= static_cast<int>(rows.size()) || c >= static_cast<int>(rows.size()))
      return '.';
    return rows[r][c];
  }
};

std::uint8_t gray(char c) {
  switch (c) {
    case '#':
      return 0;
    case 'B':
      return 29;
    case 'd':
      return 150;
    case 'R':
      return 76;
    default:
      return 255;
  }
}

// Grey frames, the newest last (older frames: all clean, which must not matter).
std::vector<std::uint8_t> gray_frames(const Window& w, FeatureSpec& spec) {
  spec = FeatureSpec{};
  spec.encoding = Encoding::kCellOneHot;
  spec.frames = 4;
  spec.frame_cells = kCells;
  spec.side = kSide;
  spec.frames_used = 1;
  std::vector<std::uint8_t> obs(4 * kCells, 255);
  for (int r = 0; r < kSide; ++r)
    for (int c = 0; c < kSide; ++c) obs[3 * kCells + r * kSide + c] = gray(w.at(r, c));
  return obs;
}

// The memory observation's level 0 (one-hot planes in MemoryKind order), one level, the two
// summaries.
std::vector<std::uint8_t> memory_planes(const Window& w, FeatureSpec& spec) {
  spec = FeatureSpec{};
  spec.encoding = Encoding::kMemory;
  spec.frames = spec.frames_used = 1;
  spec.frame_cells = kCells;
  spec.side = kSide;
  spec.levels = 1;
  std::vector<std::uint8_t> obs(8 * kCells, 0);
  for (int r = 0; r < kSide; ++r) {
    for (int c = 0; c < kSide; ++c) {
      const char k = w.at(r, c);
      const int kind = k == '#'   ? svc::v1::MEMORY_KIND_WALL
                       : k == 'B' ? svc::v1::MEMORY_KIND_HEAVY_DIRT
                       : k == 'd' ? svc::v1::MEMORY_KIND_DIRT
                       : k == 'R' ? svc::v1::MEMORY_KIND_VISITED
                                  : svc::v1::MEMORY_KIND_CLEAN;
      obs[kind * kCells + r * kSide + c] = 255;
    }
  }
  return obs;
}

int change(const Window& w, int action) {
  FeatureSpec gray_spec, memory_spec;
  const auto g = gray_frames(w, gray_spec);
  const auto m = memory_planes(w, memory_spec);
  const int in_gray = lone_dirt_change(g, gray_spec, action);
  CHECK(lone_dirt_change(m, memory_spec, action) == in_gray);
  return in_gray;
}

}  // namespace

TEST_CASE("Only a move onto dirt changes the lone-dirt count") {
  const Window w{{".....", ".#...", "..Rd.", "...dd", "....."}};
  CHECK(change(w, kUp) == 0);                                 // onto clean
  CHECK(change(w, kStop) == 0);                               // STOP
  CHECK(change(Window{{"...", ".R#", "..."}}, kRight) == 0);  // into a wall
  CHECK(change(Window{{"...", ".RB", "..."}}, kRight) == 0);  // onto heavy dirt
}

TEST_CASE("Cleaning a lone cell is one lone cell fewer") {
  CHECK(change(Window{{".....", ".....", "..Rd.", ".....", "....."}}, kRight) == -1);
  // Dirt diagonal to it is no neighbour: still lone.
  CHECK(change(Window{{".....", "....d", "..Rd.", "....d", "....."}}, kRight) == -1);
}

TEST_CASE("Cutting off the end of a chain leaves one lone cell more") {
  // R d d: the first is not lone; once it is cleaned, the second has no dirt beside it.
  CHECK(
      change(Window{{".......", ".......", ".......", "...Rdd.", ".......", ".......", "......."}},
             kRight) == 1);
  // Entering the middle of d d d from below cuts both ends off.
  CHECK(
      change(Window{{".......", ".......", "..ddd..", "...R...", ".......", ".......", "......."}},
             kUp) == 2);
  // A neighbour that keeps another dirt neighbour is not cut off.
  CHECK(
      change(Window{{".......", "..dd...", "..d....", "..R....", ".......", ".......", "......."}},
             kUp) == 0);
  // Left and down, in the memory observation as in grey frames.
  CHECK(
      change(Window{{".......", ".......", ".......", ".ddR...", ".......", ".......", "......."}},
             kLeft) == 1);
  CHECK(
      change(Window{{".......", ".......", ".......", "...R...", "...d...", "..dd...", "......."}},
             kDown) == 0);
}
