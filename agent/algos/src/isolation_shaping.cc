#include "svc/agent/isolation_shaping.h"

#include <stdexcept>

#include "memory_layout.h"
#include "svc/v1/vocabulary.h"

namespace svc::agent {
namespace {

// Each move's row and column offset (svc.proto's Action), indexed by action.
constexpr int kRow[] = {SVC_V1_ACTION_ROWS};
constexpr int kCol[] = {SVC_V1_ACTION_COLS};
constexpr int kMoves = SVC_V1_MOVES;

// Whether window cell (row, col) is dirt; outside the window counts as not.
class DirtWindow {
 public:
  DirtWindow(std::span<const std::uint8_t> observation, const FeatureSpec& spec)
      : side_(spec.side) {
    if (spec.encoding == Encoding::kMemory) {
      plane_ = observation.data() + v1::MEMORY_KIND_DIRT * spec.frame_cells;
      dirt_value_ = 0;  // any nonzero byte: level 0 is one-hot 0/255
    } else if (spec.encoding == Encoding::kCellOneHot) {
      plane_ = observation.data() + (spec.frames - 1) * spec.frame_cells;  // the newest frame
      dirt_value_ = memory_layout::cell_gray(v1::CELL_DIRT);
    } else {
      throw std::invalid_argument("isolation shaping needs the one-hot or memory encoding");
    }
  }
  bool dirt(int row, int col) const {
    if (row < 0 || col < 0 || row >= side_ || col >= side_) return false;
    const std::uint8_t v = plane_[row * side_ + col];
    return dirt_value_ ? v == dirt_value_ : v != 0;
  }
  // A dirt cell with no dirt 4-neighbour, `cleaned` (row, col) not counting as dirt.
  bool lone(int row, int col, int cleaned_row = -1, int cleaned_col = -1) const {
    for (int a = 0; a < kMoves; ++a) {
      const int r = row + kRow[a], c = col + kCol[a];
      if ((r != cleaned_row || c != cleaned_col) && dirt(r, c)) return false;
    }
    return true;
  }

 private:
  int side_;
  const std::uint8_t* plane_;
  std::uint8_t dirt_value_;
};

}  // namespace

int lone_dirt_change(std::span<const std::uint8_t> observation, const FeatureSpec& spec,
                     int action) {
  if (action < 0 || action >= kMoves) return 0;
  if (spec.side < 5)
    throw std::invalid_argument("isolation shaping needs a sensor window of radius 2 or more");
  const DirtWindow w(observation, spec);
  const int centre = spec.side / 2;
  const int row = centre + kRow[action], col = centre + kCol[action];
  if (!w.dirt(row, col)) return 0;
  int change = w.lone(row, col) ? -1 : 0;
  for (int a = 0; a < kMoves; ++a) {
    const int r = row + kRow[a], c = col + kCol[a];
    if (w.dirt(r, c) && !w.lone(r, c) && w.lone(r, c, row, col)) ++change;
  }
  return change;
}

}  // namespace svc::agent
