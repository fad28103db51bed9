#include "svc/sim/block_grid.h"

#include <cstring>

#include "heap_bytes.h"

namespace svc::sim {
namespace {

constexpr int kUnknown = static_cast<int>(Known::kUnknown);

// A crop row is short (11 bytes by default) and its length known only at run time, where a
// memcpy call costs more than the copy: two overlapping 8-byte moves do rows of 8..16.
inline void copy_row(std::uint8_t* out, const std::uint8_t* src, int n) {
  if (n >= 8 && n <= 16) {
    std::uint64_t head, tail;
    std::memcpy(&head, src, 8);
    std::memcpy(&tail, src + n - 8, 8);
    std::memcpy(out, &head, 8);
    std::memcpy(out + n - 8, &tail, 8);
  } else {
    std::memcpy(out, src, n);
  }
}

// Rows (or columns) -radius .. n - 1 + radius are where the sensor reaches; their blocks are
// floor(i / scale) + radius, counted from the grid's first row. i + radius * scale is never
// negative, so the division floors.
std::vector<int> block_indices(int n, int scale, int radius) {
  std::vector<int> out(std::size_t(n) + 2 * radius);
  for (int i = -radius; i < n + radius; ++i) out[i + radius] = (i + radius * scale) / scale;
  return out;
}

}  // namespace

void BlockGrid::reset(int scale, int radius, int height, int width) {
  scale_ = scale;
  radius_ = radius;
  // A crop around the robot (rows 0..height-1) spans blocks floor(row/s) - r .. + r; cells
  // the sensor showed outside the map fall into those blocks too.
  rows_ = (height - 1) / scale + 2 * radius + 1;
  cols_ = (width - 1) / scale + 2 * radius + 1;
  plane_ = std::size_t(rows_) * cols_;
  block_row_ = block_indices(height, scale, radius);
  block_col_ = block_indices(width, scale, radius);

  const int cells = scale * scale;
  encode_.resize(std::size_t(cells) + 1);
  // ceil(255 n / s^2): a single cell of a kind stays visible at every scale.
  for (int n = 0; n <= cells; ++n)
    encode_[n] = static_cast<std::uint8_t>((255 * n + cells - 1) / cells);

  // Every block starts all UNKNOWN, including cells beyond the sensor's reach.
  bytes_.assign(plane_ * kNumKnownKinds, 0);
  std::memset(bytes_.data() + plane_ * kUnknown, 255, plane_);
  if (scale > 1) {
    counts_.assign(plane_ * kNumKnownKinds, 0);
    std::fill_n(counts_.begin() + plane_ * kUnknown, plane_, static_cast<std::uint16_t>(cells));
  } else {
    counts_.clear();
  }
}

void BlockGrid::change(int row, int col, Known before, Known after) {
  const std::size_t b = block_of(row, col);
  const std::size_t from = plane_ * static_cast<int>(before) + b;
  const std::size_t to = plane_ * static_cast<int>(after) + b;
  if (scale_ == 1) {
    bytes_[from] = 0;
    bytes_[to] = 255;
    return;
  }
  bytes_[from] = encode_[--counts_[from]];
  bytes_[to] = encode_[++counts_[to]];
}

void BlockGrid::crop(Origin origin, std::uint8_t* out) const {
  const int side = 2 * radius_ + 1;
  const std::uint8_t* first = bytes_.data() + std::size_t(origin.row) * cols_ + origin.col;
  for (int kind = 0; kind < kNumKnownKinds; ++kind) {
    const std::uint8_t* src = first + plane_ * kind;
    for (int y = 0; y < side; ++y, out += side) copy_row(out, src + std::size_t(y) * cols_, side);
  }
}

void BlockGrid::patch(Origin origin, int row, int col, Known before, Known after,
                      std::uint8_t* out) const {
  const int side = 2 * radius_ + 1;
  const int y = block_row_[row + radius_] - origin.row;
  const int x = block_col_[col + radius_] - origin.col;
  if (y < 0 || x < 0 || y >= side || x >= side) return;
  const std::size_t b = block_of(row, col);
  const std::size_t at = std::size_t(y) * side + x, plane = std::size_t(side) * side;
  out[plane * static_cast<int>(before) + at] = bytes_[plane_ * static_cast<int>(before) + b];
  out[plane * static_cast<int>(after) + at] = bytes_[plane_ * static_cast<int>(after) + b];
}

std::size_t BlockGrid::heap_bytes() const {
  return heap_bytes_of(block_row_, block_col_, counts_, bytes_, encode_);
}

}  // namespace svc::sim
