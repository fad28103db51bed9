#include "svc/agent/features.h"

#include <array>
#include <cmath>
#include <stdexcept>

#include "memory_layout.h"
#include "svc/agent/observation_queries.h"

namespace svc::agent {
namespace {

constexpr int kKinds = 5;  // one-hot channels: the cell kinds but the robot

// Grey level -> one-hot channel (the Cell number, svc.proto's table), -1 for the robot and
// levels that are no cell's.
constexpr std::array<std::int8_t, 256> make_channels() {
  std::array<std::int8_t, 256> c{};
  for (auto& x : c) x = -1;
#define SVC_CHANNEL(constant, name, number, r, g, b, gray) \
  if (number < kKinds) c[gray] = number;
  SVC_V1_CELLS(SVC_CHANNEL)
#undef SVC_CHANNEL
  return c;
}
constexpr auto kChannel = make_channels();

using namespace memory_layout;  // the memory observation's planes, the cells' grey levels
constexpr int kMoves = SVC_V1_MOVES;
constexpr int kCoarseKinds[] = {v1::MEMORY_KIND_UNKNOWN, v1::MEMORY_KIND_WALL,
                                v1::MEMORY_KIND_DIRT};
static_assert(SVC_V1_MEMORY_SUMMARY_PLANES == 2, "append_memory reads two summaries");

// The inputs: the summaries as four, the compass as each target's move bits, then each
// target's distance.
constexpr int kSummaries = 4;
constexpr int kCompassInputs = kCompassTargets * (kMoves + 1);

int memory_fine_inputs(const FeatureSpec& s) {
  return kLevelPlanes * s.frame_cells + (s.bumper ? kMoves : 0) + kSummaries +
         (s.compass ? kCompassInputs : 0);
}

void append_memory(std::span<const std::uint8_t> obs, const FeatureSpec& s, nn::SparseBatch& out,
                   int bumped) {
  const int plane = s.frame_cells;
  auto level_plane = [&](int level, int kind) {
    return obs.data() + (kLevelPlanes * level + kind) * plane;
  };
  // Level 0: one-hot (bytes 0 or 255).
  for (int kind = 0; kind < kLevelPlanes; ++kind) {
    const std::uint8_t* p = level_plane(0, kind);
    for (int cell = 0; cell < plane; ++cell)
      if (p[cell]) out.add(kind * plane + cell);
  }
  int next = kLevelPlanes * plane;
  if (s.bumper) {
    if (bumped >= 0) out.add(next + bumped);
    next += kMoves;
  }
  const auto [dirt, frontier] = memory_summaries(obs, s);
  const double scale = 1.0 / std::log(256.0);
  if (dirt == 0) out.add(next);
  if (frontier == 0) out.add(next + 1);
  if (dirt) out.add(next + 2, static_cast<nn::Scalar>(std::log1p(dirt) * scale));
  if (frontier) out.add(next + 3, static_cast<nn::Scalar>(std::log1p(frontier) * scale));
  next += kSummaries;
  if (s.compass) {
    // Constant planes per target: the moves (0 or 255), then the distance.
    const std::uint8_t* c = obs.data() + static_cast<std::size_t>(compass_plane(s)) * plane;
    for (int target = 0; target < kCompassTargets; ++target) {
      for (int move = 0; move < kMoves; ++move)
        if (c[static_cast<std::size_t>(kCompassTargetPlanes * target + move) * plane])
          out.add(next + kMoves * target + move);
      const int distance =
          c[static_cast<std::size_t>(kCompassTargetPlanes * target + kMoves) * plane];
      if (distance)
        out.add(next + kMoves * kCompassTargets + target,
                static_cast<nn::Scalar>(std::log1p(distance) * scale));
    }
    next += kCompassInputs;
  }
  // Levels 1..: the coarse part.
  constexpr nn::Scalar kByte = nn::Scalar(1) / nn::Scalar(255);
  for (int level = 1; level < s.levels; ++level) {
    for (int kind : kCoarseKinds) {
      const std::uint8_t* p = level_plane(level, kind);
      for (int cell = 0; cell < plane; ++cell)
        if (p[cell]) out.add(next + cell, static_cast<nn::Scalar>(p[cell]) * kByte);
      next += plane;
    }
  }
  // A block's known dirt as present or not: a lone cell in a 27 x 27 block is a byte of 1,
  // an input of 1/255 above, too faint for the policy to head for; here it is a 1.
  if (s.dirt_presence) {
    for (int level = 1; level < s.levels; ++level) {
      const std::uint8_t* p = level_plane(level, v1::MEMORY_KIND_DIRT);
      for (int cell = 0; cell < plane; ++cell)
        if (p[cell]) out.add(next + cell);
      next += plane;
    }
  }
}

}  // namespace

int FeatureSpec::inputs() const {
  switch (encoding) {
    case Encoding::kGray:
      return frames * frame_cells;
    case Encoding::kCellOneHot:
      return frames_used * frame_cells * kKinds + (bumper ? kMoves : 0);
    case Encoding::kMemory:
      return memory_fine_inputs(*this) +
             (static_cast<int>(std::size(kCoarseKinds)) + (dirt_presence ? 1 : 0)) * (levels - 1) *
                 frame_cells;
  }
  return 0;
}

int FeatureSpec::split() const {
  return encoding == Encoding::kMemory ? memory_fine_inputs(*this) : inputs();
}

void to_gray_features(std::span<const std::uint8_t> observation, nn::Matrix& out,
                      Eigen::Index column) {
  constexpr nn::Scalar kScale = nn::Scalar(1) / nn::Scalar(255);
  nn::Scalar* dst = out.col(column).data();
  for (std::size_t i = 0; i < observation.size(); ++i)
    dst[i] = static_cast<nn::Scalar>(observation[i]) * kScale;
}

nn::Matrix to_gray_features(const Observations& observations) {
  nn::Matrix out(static_cast<Eigen::Index>(observations.size), observations.count);
  for (int i = 0; i < observations.count; ++i) to_gray_features(observations[i], out, i);
  return out;
}

void to_features(std::span<const std::uint8_t> observation, const FeatureSpec& spec,
                 nn::Matrix& out, Eigen::Index column) {
  if (spec.encoding == Encoding::kGray) return to_gray_features(observation, out, column);
  nn::SparseBatch one(spec.inputs());
  append_sparse_features(observation, spec, one);
  auto col = out.col(column);
  col.setZero();
  for (int k = one.begin(0); k < one.end(0); ++k) col(one.indices()[k]) = one.values()[k];
}

nn::Matrix to_features(const Observations& observations, const FeatureSpec& spec) {
  nn::Matrix out(spec.inputs(), observations.count);
  for (int i = 0; i < observations.count; ++i) to_features(observations[i], spec, out, i);
  return out;
}

void append_sparse_features(std::span<const std::uint8_t> observation, const FeatureSpec& spec,
                            nn::SparseBatch& out, int bumped) {
  if (spec.encoding == Encoding::kGray)
    throw std::invalid_argument("sparse features need the one-hot or memory encoding");
  if (spec.encoding == Encoding::kMemory) {
    append_memory(observation, spec, out, bumped);
    out.end_column();
    return;
  }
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

void to_sparse_features(const Observations& observations, const FeatureSpec& spec,
                        nn::SparseBatch& out, std::span<const int> bumped) {
  out.clear(spec.inputs());
  for (int i = 0; i < observations.count; ++i)
    append_sparse_features(observations[i], spec, out,
                           bumped.empty() ? -1 : bumped[static_cast<std::size_t>(i)]);
}

}  // namespace svc::agent
