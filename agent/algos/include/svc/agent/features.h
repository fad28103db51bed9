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
  int side = 11;          // of one frame: 2 x view_radius + 1
  int frames_used = 4;    // one-hot: the newest frames encoded
  // One-hot: four more inputs, the robot's bumper - "the move I tried last hit a wall" - one
  // for each move (bumped_move below).
  bool bumper = false;
  int inputs() const;
};

// The move whose bump the observation shows - `last_action` (0..3) when the newest two frames
// are the same window, the robot having stayed where it was - or -1. (A real robot feels this
// in its bumper. Without it, a policy that sees no dirt and a wall ahead sees the same state
// after each bump, and may bump for the rest of the episode.)
int bumped_move(std::span<const std::uint8_t> observation, const FeatureSpec& spec,
                int last_action);

nn::Matrix to_features(const Observations& observations, const FeatureSpec& spec);
void to_features(std::span<const std::uint8_t> observation, const FeatureSpec& spec,
                 nn::Matrix& out, Eigen::Index column);

// The one-hot encoding as a sparse batch (one column per copy, the same inputs as above):
// the first layer then adds one weight column per visible cell instead of a dense product.
// `bumped` (with spec.bumper): each copy's bumped_move(), -1 for none.
void to_sparse_features(const Observations& observations, const FeatureSpec& spec,
                        nn::SparseBatch& out, std::span<const int> bumped = {});
// Appends one observation's column to `out`.
void append_sparse_features(std::span<const std::uint8_t> observation, const FeatureSpec& spec,
                            nn::SparseBatch& out, int bumped = -1);

// True when the newest frame shows a wall on all four sides of the robot: no move can do
// anything but hit one. The learners then STOP - the one action left that does not - since
// with only the four moves a walled-in start (about one map in a hundred at 100 x 100) would
// otherwise bump for the whole episode.
bool walled_in(std::span<const std::uint8_t> observation, const FeatureSpec& spec);
constexpr std::uint8_t kStopAction = 4;

// The grey encoding of all bytes (SVC-A2C's input).
nn::Matrix to_features(const Observations& observations);
void to_features(std::span<const std::uint8_t> observation, nn::Matrix& out, Eigen::Index column);

}  // namespace svc::agent
