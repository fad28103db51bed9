// Observations as network input, one column per copy.
//
// kGray: every byte scaled to [0, 1] (the paper's input: the stacked grey frames flattened).
// kCellOneHot: each cell of the newest `frames` frames as five 0/1 inputs - wall, heavy dirt,
//   dirt, clean, visited - read back from SPEC.md's grey levels (the robot's own cell, always
//   the centre, is all zeros). On grey levels a network must carve "dirt" (150) out of the
//   middle of the range between robot (76) and visited (226) before it can even see a goal;
//   one input per kind makes "dirt to the left" a single weight, and the policy-gradient
//   agents learn in minutes what takes them hours on grey.
#pragma once

#include <cstdint>
#include <span>

#include "svc/agent/agent.h"
#include "svc/nn/scalar.h"
#include "svc/nn/sparse.h"

namespace svc::agent {

enum class Encoding { kGray, kCellOneHot };

struct FeatureSpec {
  Encoding encoding = Encoding::kGray;
  int frames = 4;         // frames in the observation
  int frame_cells = 121;  // cells of one frame
  int frames_used = 4;    // one-hot: the newest frames encoded
  int inputs() const;
};

nn::Matrix to_features(const Observations& observations, const FeatureSpec& spec);
void to_features(std::span<const std::uint8_t> observation, const FeatureSpec& spec,
                 nn::Matrix& out, Eigen::Index column);

// The one-hot encoding as a sparse batch (one column per copy, the same inputs as above):
// the first layer then adds one weight column per visible cell instead of a dense product.
void to_sparse_features(const Observations& observations, const FeatureSpec& spec,
                        nn::SparseBatch& out);
// Appends one observation's column to `out`.
void append_sparse_features(std::span<const std::uint8_t> observation, const FeatureSpec& spec,
                            nn::SparseBatch& out);

// The grey encoding of all bytes (SVC-A2C's input).
nn::Matrix to_features(const Observations& observations);
void to_features(std::span<const std::uint8_t> observation, nn::Matrix& out, Eigen::Index column);

}  // namespace svc::agent
