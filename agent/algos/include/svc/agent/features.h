// Observations as network input, one column per copy.
//
// kGray: every byte scaled to [0, 1] (the paper's input: the stacked grey frames flattened).
// kCellOneHot: each cell of the newest `frames` frames as five 0/1 inputs - wall, heavy dirt,
//   dirt, clean, visited - read back from the grey levels (docs/world.md, Grid and cells; the
//   robot's own cell, always the centre, is all zeros). On grey levels a network must carve "dirt"
//   (150) out of the middle of the range between robot (76) and visited (226) before it can even
//   see a goal; one input per kind makes "dirt to the left" a single weight, and the
//   policy-gradient agents learn in minutes what takes them hours on grey.
// kMemory: the memory observation (svc.proto, OBSERVATION_MODE_MEMORY) in two parts. The fine
//   part: level 0 (the window) as six 0/1 inputs per cell, the bumper (below) and the two
//   summaries - reachable known dirt d and frontier f - as [d = 0], [f = 0], ln(1+d)/ln 256
//   and ln(1+f)/ln 256; with the compass (memory_compass=1), its eight move bits and both
//   distances as ln(1+d)/ln 256. The coarse part: the UNKNOWN, WALL and DIRT planes of levels 1..
//   as byte/255 (where there is dirt, what is left to explore, and what stands in the way; the
//   other kinds follow from them); with dirt_presence, then the DIRT planes of levels 1.. again
//   as 0/1, a block with any known dirt a 1 (a lone dirt cell far away is otherwise an input
//   of 1/255). The fine part is sparse and rich, the coarse part dense: split() is where the
//   second begins, for a first layer that treats them apart.
#pragma once

#include <cstdint>
#include <span>

#include "svc/agent/agent.h"
#include "svc/nn/scalar.h"
#include "svc/nn/sparse.h"

namespace svc::agent {

enum class Encoding { kGray, kCellOneHot, kMemory };

struct FeatureSpec {
  Encoding encoding = Encoding::kGray;
  int frames = 4;         // frames in the observation (memory: 1)
  int frame_cells = 121;  // cells of one frame (memory: of one plane)
  int side = 11;          // of one frame: 2 x view_radius + 1
  int frames_used = 4;    // one-hot: the newest frames encoded
  int levels = 0;         // memory: the observation's levels
  bool compass = false;   // memory: the ten compass planes follow the summaries
  // Four more inputs, the robot's bumper - "the move I tried last hit a wall" - one for each
  // move (bumped_move, observation_queries.h); one-hot and memory encodings.
  bool bumper = false;
  // Memory: the coarse levels' known dirt once more, as present (1) or not (parameter
  // dirt_presence).
  bool dirt_presence = false;
  int inputs() const;
  // Memory: the inputs of the fine part, [0, split()); the rest are the coarse part.
  int split() const;
};

nn::Matrix to_features(const Observations& observations, const FeatureSpec& spec);
void to_features(std::span<const std::uint8_t> observation, const FeatureSpec& spec,
                 nn::Matrix& out, Eigen::Index column);

// The one-hot and memory encodings as a sparse batch (one column per copy, the same inputs
// as above): the first layer then adds one weight column per entry instead of a dense
// product. `bumped` (with spec.bumper): each copy's bumped_move(), -1 for none.
void to_sparse_features(const Observations& observations, const FeatureSpec& spec,
                        nn::SparseBatch& out, std::span<const int> bumped = {});
// Appends one observation's column to `out`.
void append_sparse_features(std::span<const std::uint8_t> observation, const FeatureSpec& spec,
                            nn::SparseBatch& out, int bumped = -1);

// The grey encoding of all bytes (SVC-A2C's input).
nn::Matrix to_gray_features(const Observations& observations);
void to_gray_features(std::span<const std::uint8_t> observation, nn::Matrix& out,
                      Eigen::Index column);

}  // namespace svc::agent
