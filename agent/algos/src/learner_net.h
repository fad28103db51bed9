// The networks of the learners, as their parameters shape them.
#pragma once

#include "svc/agent/features.h"
#include "svc/agent/parameters.h"
#include "svc/nn/mlp.h"

namespace svc::agent {

// The widest layer a parameter may ask for: far above any that trains here, far below one
// that would not fit in memory.
constexpr int kMaxLayerWidth = 65536;

// A policy or value network of the policy-gradient learners: hidden1 and hidden2 ReLU units
// (256, 64), or for the memory encoding a first layer split between the fine part (hidden1
// units) and the coarse part (coarse_hidden, 64) - the coarse planes are dense, and a wide
// layer over them would cost several times the rest of the network. With memory_levels 1
// there is no coarse part, and the network is the plain one.
inline nn::Sequential make_learner_net(const FeatureSpec& f, Parameters& p, nn::Rng& rng,
                                       int outputs, double output_gain) {
  const int h1 = p.integer_in("hidden1", 256, 1, kMaxLayerWidth);
  const int h2 = p.integer_in("hidden2", 64, 1, kMaxLayerWidth);
  if (f.encoding == Encoding::kMemory && f.split() < f.inputs())
    return nn::make_split_mlp(f.inputs(), f.split(), h1,
                              p.integer_in("coarse_hidden", 64, 1, kMaxLayerWidth), {h2}, outputs,
                              rng, output_gain);
  return nn::make_mlp(f.inputs(), {h1, h2}, outputs, rng, output_gain);
}

}  // namespace svc::agent
