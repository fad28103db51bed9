// What every learner takes from the environment's spec: the size of an observation, the
// actions it chooses among, and how its input is encoded.
#pragma once

#include <algorithm>
#include <cstddef>
#include <stdexcept>
#include <string>

#include "memory_layout.h"
#include "svc/agent/features.h"
#include "svc/agent/parameters.h"
#include "svc/v1/svc.pb.h"
#include "svc/v1/vocabulary.h"

namespace svc::agent {

inline int observation_inputs(const v1::EnvSpec& spec) {
  std::size_t n = 1;
  for (auto d : spec.observation_shape()) n *= d;
  if (spec.observation_shape().empty() || n == 0)
    throw std::invalid_argument("the environment's spec has no observation shape");
  return static_cast<int>(n);
}

inline int action_count(const v1::EnvSpec& spec) {
  return spec.num_actions() ? static_cast<int>(spec.num_actions()) : 5;
}

// The policy-gradient agents choose among the four moves unless with_stop=1, like the random
// walk: STOP ends the episode at a cost of one per dirt cell left, and a policy still
// exploring draws it every few steps, so most early episodes would be a few steps long.
inline int policy_actions(const v1::EnvSpec& spec, Parameters& p) {
  return p.integer("with_stop", 0) ? action_count(spec) : std::min(4, action_count(spec));
}

// The input encoding of the learners: the memory encoding for the memory observation, else
// from their parameters "onehot" (1: cell kinds, 0: grey levels) and "frames" (one-hot: how
// many of the newest frames), "bumper", and for the memory encoding "dirt_presence"
// (features.h).
inline FeatureSpec feature_spec(const v1::EnvSpec& spec, Parameters& p, int default_frames) {
  FeatureSpec f;
  const auto& shape = spec.observation_shape();
  const auto mode = spec.config().observation();
  if (shape.size() != 3 || mode == v1::OBSERVATION_MODE_RGB || mode == v1::OBSERVATION_MODE_CELLS)
    throw std::invalid_argument(
        "the agents need the gray observation [frames][side][side] or the memory observation");
  f.bumper = p.integer("bumper", 0) != 0;
  if (mode == v1::OBSERVATION_MODE_MEMORY) {
    f.encoding = Encoding::kMemory;
    f.frames = f.frames_used = 1;
    f.frame_cells = static_cast<int>(shape[1] * shape[2]);
    f.side = static_cast<int>(shape[2]);
    f.compass = spec.config().memory_compass() != 0;
    f.dirt_presence = p.integer("dirt_presence", 0) != 0;
    // svc.proto's layout: a level's planes, the summaries, the compass.
    using memory_layout::kLevelPlanes;
    const int extra = SVC_V1_MEMORY_SUMMARY_PLANES + (f.compass ? SVC_V1_MEMORY_COMPASS_PLANES : 0);
    f.levels = (static_cast<int>(shape[0]) - extra) / kLevelPlanes;
    if (f.levels < 1 || static_cast<int>(shape[0]) != kLevelPlanes * f.levels + extra)
      throw std::invalid_argument("memory observation: expected " + std::to_string(kLevelPlanes) +
                                  " x levels + " + std::to_string(extra) + " planes");
    return f;
  }
  f.frames = static_cast<int>(shape[0]);
  f.frame_cells = static_cast<int>(shape[1] * shape[2]);
  f.side = static_cast<int>(shape[2]);
  f.encoding = p.integer("onehot", 1) ? Encoding::kCellOneHot : Encoding::kGray;
  f.frames_used = p.integer("frames", std::min(default_frames, f.frames));
  if (f.frames_used < 1 || f.frames_used > f.frames)
    throw std::invalid_argument("parameter frames: between 1 and the observation's frames");
  if (f.bumper && f.frames < 2)
    throw std::invalid_argument("parameter bumper: needs observations of 2 frames or more");
  return f;
}

}  // namespace svc::agent
