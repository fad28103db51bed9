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
  // move (bumped_move below); one-hot and memory encodings.
  bool bumper = false;
  // Memory: the coarse levels' known dirt once more, as present (1) or not (parameter
  // dirt_presence).
  bool dirt_presence = false;
  int inputs() const;
  // Memory: the inputs of the fine part, [0, split()); the rest are the coarse part.
  int split() const;
};

// The move whose bump the observation shows - `last_action` (0..3) when the robot stayed
// where it was: the newest two frames are the same window (one-hot: `previous` is not needed)
// or, in memory mode, the window's planes equal those of `previous`, the observation before
// - or -1. (A real robot feels this in its bumper. Without it, a policy that sees no dirt
// and a wall ahead sees the same state after each bump, and may bump for the rest of the
// episode.)
int bumped_move(std::span<const std::uint8_t> observation, std::span<const std::uint8_t> previous,
                const FeatureSpec& spec, int last_action);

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

// The memory observation's two summaries (docs/world.md, The memory observation): reachable
// known dirt and frontier, each counted to 255. Needs the memory encoding.
struct MemorySummaries {
  int known_dirt = 0;
  int frontier = 0;
};
MemorySummaries memory_summaries(std::span<const std::uint8_t> observation,
                                 const FeatureSpec& spec);

// True when the observation shows a wall on all four sides of the robot: no move can do
// anything but hit one. The learners then STOP - the one action left that does not - since
// with only the four moves a walled-in start (about one map in a hundred at 100 x 100) would
// otherwise bump for the whole episode.
bool walled_in(std::span<const std::uint8_t> observation, const FeatureSpec& spec);
// The moves into a wall the observation shows beside the robot: bit a for action a (0..3).
// The sensor always shows the four neighbours, so a learner that masks these never collides.
std::uint8_t blocked_moves(std::span<const std::uint8_t> observation, const FeatureSpec& spec);
constexpr std::uint8_t kStopAction = 4;
// What following the compass would do (spec.compass): bit a for each move that starts a
// shortest known path to the nearest known dirt, else to the nearest frontier, else the STOP
// bit (nothing left to find or clean). 0 without the compass.
std::uint8_t compass_actions(std::span<const std::uint8_t> observation, const FeatureSpec& spec);

// The grey encoding of all bytes (SVC-A2C's input).
nn::Matrix to_features(const Observations& observations);
void to_features(std::span<const std::uint8_t> observation, nn::Matrix& out, Eigen::Index column);

}  // namespace svc::agent
