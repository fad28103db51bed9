// Potential-based reward shaping (Ng, Harada & Russell 1999) for the learners, in training
// only: Phi(s) = -weight x (dirt cells none of whose four neighbours is dirt). Such a lone
// cell costs a trip of its own - in and out over cells already clean - and the trip may come
// thousands of steps after the move that cut it off, far beyond what a discount of 0.99 lets
// the move feel. Shaped, the move pays at once: cutting a cell off costs `weight`, cleaning a
// lone cell earns it back.
//
// Phi changes only where the robot cleans: entering dirt cell A turns A clean (one lone cell
// fewer if A was lone) and may leave each dirt neighbour of A without a dirt neighbour. All of
// this lies within two cells of the robot, inside any sensor window of radius 2 or more, so
// the learner computes Phi(s') - Phi(s) exactly from the observation it acted on and its
// move, on the true map - no knowledge the observation lacks, and no input to the policy.
// Summed over an episode the shaping is weight x (lone cells at the start - at the end): the
// first is the map's, whatever the policy; the second charges lone dirt left behind, which
// the task's own STOP penalty already prices at one per dirt cell left.
#pragma once

#include <cstdint>
#include <span>

#include "svc/agent/features.h"

namespace svc::agent {

// Lone dirt cells after the move minus before it (only entering dirt changes anything): +1 per
// neighbour cut off, -1 when the cell entered was lone itself. 0 for STOP, a wall and a move
// onto anything but dirt. Needs the one-hot (grey frames) or memory encoding.
int lone_dirt_change(std::span<const std::uint8_t> observation, const FeatureSpec& spec,
                     int action);

}  // namespace svc::agent
