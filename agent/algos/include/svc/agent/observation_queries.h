// Observation queries: facts the learners read off one observation without encoding it as
// network input - which moves a wall blocks (the wall mask), whether the robot is walled in
// (the forced STOP), where the compass points (the compass prior and controller), whether the
// last move bumped (the bumper input) and the memory observation's two counts (the evaluator,
// the memory encoding). They take the FeatureSpec only to know where things lie in the
// observation (features.h holds the encodings themselves).
#pragma once

#include <cstdint>
#include <span>

#include "svc/agent/features.h"

namespace svc::agent {

// The move whose bump the observation shows - `last_action` (0..3) when the robot stayed
// where it was: the newest two frames are the same window (one-hot: `previous` is not needed)
// or, in memory mode, the window's planes equal those of `previous`, the observation before
// - or -1. (A real robot feels this in its bumper. Without it, a policy that sees no dirt
// and a wall ahead sees the same state after each bump, and may bump for the rest of the
// episode.)
int bumped_move(std::span<const std::uint8_t> observation, std::span<const std::uint8_t> previous,
                const FeatureSpec& spec, int last_action);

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

}  // namespace svc::agent
