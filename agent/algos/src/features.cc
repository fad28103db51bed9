#include "svc/agent/features.h"

#include <algorithm>
#include <array>
#include <stdexcept>

namespace svc::agent {
namespace {

constexpr int kKinds = 5;

// Grey level -> one-hot channel (SPEC.md's table), -1 for the robot and unknown levels.
constexpr std::array<std::int8_t, 256> make_channels() {
  std::array<std::int8_t, 256> c{};
  for (auto& x : c) x = -1;
  c[0] = 0;    // WALL
  c[29] = 1;   // HEAVY_DIRT
  c[150] = 2;  // DIRT
  c[255] = 3;  // CLEAN
  c[226] = 4;  // VISITED
  return c;
}
constexpr auto kChannel = make_channels();

}  // namespace

int FeatureSpec::inputs() const {
  return encoding == Encoding::kGray ? frames * frame_cells
                                     : frames_used * frame_cells * kKinds + (bumper ? 4 : 0);
}

void to_features(std::span<const std::uint8_t> observation, nn::Matrix& out, Eigen::Index column) {
  constexpr nn::Scalar kScale = nn::Scalar(1) / nn::Scalar(255);
  nn::Scalar* dst = out.col(column).data();
  for (std::size_t i = 0; i < observation.size(); ++i)
    dst[i] = static_cast<nn::Scalar>(observation[i]) * kScale;
}

nn::Matrix to_features(const Observations& observations) {
  nn::Matrix out(static_cast<Eigen::Index>(observations.size), observations.count);
  for (int i = 0; i < observations.count; ++i) to_features(observations[i], out, i);
  return out;
}

void to_features(std::span<const std::uint8_t> observation, const FeatureSpec& spec,
                 nn::Matrix& out, Eigen::Index column) {
  if (spec.encoding == Encoding::kGray) return to_features(observation, out, column);
  auto col = out.col(column);
  col.setZero();
  const int first = spec.frames - spec.frames_used;  // frames are oldest first
  for (int f = 0; f < spec.frames_used; ++f) {
    const std::uint8_t* frame = observation.data() + (first + f) * spec.frame_cells;
    const Eigen::Index base = Eigen::Index{f} * spec.frame_cells * kKinds;
    for (int cell = 0; cell < spec.frame_cells; ++cell) {
      const int ch = kChannel[frame[cell]];
      if (ch >= 0) col(base + Eigen::Index{ch} * spec.frame_cells + cell) = 1;
    }
  }
}

int bumped_move(std::span<const std::uint8_t> observation, const FeatureSpec& spec,
                int last_action) {
  if (last_action < 0 || last_action > 3 || spec.frames < 2) return -1;
  const auto* newest = observation.data() + (spec.frames - 1) * spec.frame_cells;
  const auto* before = newest - spec.frame_cells;
  return std::equal(newest, newest + spec.frame_cells, before) ? last_action : -1;
}

void append_sparse_features(std::span<const std::uint8_t> observation, const FeatureSpec& spec,
                            nn::SparseBatch& out, int bumped) {
  if (spec.encoding != Encoding::kCellOneHot)
    throw std::invalid_argument("sparse features need the one-hot encoding");
  const int first = spec.frames - spec.frames_used;
  for (int f = 0; f < spec.frames_used; ++f) {
    const std::uint8_t* frame = observation.data() + (first + f) * spec.frame_cells;
    const int base = f * spec.frame_cells * kKinds;
    for (int cell = 0; cell < spec.frame_cells; ++cell) {
      const int ch = kChannel[frame[cell]];
      if (ch >= 0) out.add(base + ch * spec.frame_cells + cell);
    }
  }
  if (spec.bumper && bumped >= 0) out.add(spec.frames_used * spec.frame_cells * kKinds + bumped);
  out.end_column();
}

bool walled_in(std::span<const std::uint8_t> observation, const FeatureSpec& spec) {
  const std::uint8_t* frame = observation.data() + (spec.frames - 1) * spec.frame_cells;
  const int c = spec.side / 2;
  const auto wall = [&](int row, int col) { return kChannel[frame[row * spec.side + col]] == 0; };
  return wall(c - 1, c) && wall(c, c - 1) && wall(c, c + 1) && wall(c + 1, c);
}

void to_sparse_features(const Observations& observations, const FeatureSpec& spec,
                        nn::SparseBatch& out, std::span<const int> bumped) {
  out.clear(spec.inputs());
  for (int i = 0; i < observations.count; ++i)
    append_sparse_features(observations[i], spec, out,
                           bumped.empty() ? -1 : bumped[static_cast<std::size_t>(i)]);
}

nn::Matrix to_features(const Observations& observations, const FeatureSpec& spec) {
  nn::Matrix out(spec.inputs(), observations.count);
  for (int i = 0; i < observations.count; ++i) to_features(observations[i], spec, out, i);
  return out;
}

}  // namespace svc::agent
