// One scale of the memory observation: the explored map pooled into s x s blocks on a
// lattice anchored at map cell (0,0), per block and kind the count of its cells of that kind,
// already encoded as the observation's byte ceil(255 n / s^2). A changed cell costs one
// update; a crop is a few row copies. A lattice fixed to the map rather than to the robot is
// the point: pooling around the robot would recount every block at every move.
#pragma once

#include <cstdint>
#include <vector>

#include "svc/sim/explored_map.h"

namespace svc::sim {

class BlockGrid {
 public:
  // Every block a crop of (2 radius + 1)^2 blocks can reach on a height x width map, all
  // cells UNKNOWN. Reuses the storage of an earlier reset.
  void reset(int scale, int radius, int height, int width);

  // A cell of the explored map (map coordinates, as far as the sensor reaches outside)
  // changed kind.
  void change(int row, int col, Known before, Known after);

  // The top-left block of the crop around map cell (row, col), in the grid's own indices:
  // crops with the same origin cover the same blocks.
  struct Origin {
    int row = -1, col = -1;
    friend bool operator==(Origin, Origin) = default;
  };
  Origin crop_origin(int row, int col) const {
    return {block_row_[row + radius_] - radius_, block_col_[col + radius_] - radius_};
  }
  // The (2 radius + 1)^2 blocks from `origin`: one plane per kind, Known's order, row-major;
  // kNumKnownKinds * side^2 bytes.
  void crop(Origin origin, std::uint8_t* out) const;
  // After change(row, col, before, after): brings a crop from `origin` written before it up
  // to date, two bytes at most.
  void patch(Origin origin, int row, int col, Known before, Known after, std::uint8_t* out) const;

  int scale() const { return scale_; }

  std::size_t heap_bytes() const;  // as World's

 private:
  std::size_t block_of(int row, int col) const {
    return std::size_t(block_row_[row + radius_]) * cols_ + block_col_[col + radius_];
  }

  int scale_ = 1, radius_ = 0, rows_ = 0, cols_ = 0;
  std::size_t plane_ = 0;  // rows_ * cols_
  // Block row (column) in the grid of each map row (column) from -radius.
  std::vector<int> block_row_, block_col_;
  std::vector<std::uint16_t> counts_;  // per kind a plane; unused at scale 1 (bytes are 0/255)
  std::vector<std::uint8_t> bytes_;    // per kind a plane of encoded counts
  std::vector<std::uint8_t> encode_;   // count -> byte
};

}  // namespace svc::sim
