// What a2c and ppo share of their state: a separate actor and critic, one optimiser over both
// (the actor's parameters, then the critic's), the sampling generator and the update count.
// Their rollouts in progress are not kept: a checkpoint is taken or resumed where the
// episodes in flight are cut off anyway.
#pragma once

#include <cstdint>
#include <vector>

#include "svc/nn/checkpoint.h"
#include "svc/nn/optimizer.h"
#include "svc/nn/rng.h"
#include "svc/nn/sequential.h"

namespace svc::agent {

// The list the optimiser steps, in its order.
inline std::vector<nn::Parameter> actor_critic_parameters(nn::Sequential& actor,
                                                          nn::Sequential& critic) {
  auto params = actor.parameters();
  for (auto& p : critic.parameters()) params.push_back(p);
  return params;
}

inline void save_actor_critic(nn::CheckpointWriter& w, nn::Sequential& actor,
                              nn::Sequential& critic, const nn::Optimizer& optimizer,
                              const nn::Rng& rng, std::uint64_t updates) {
  w.add("actor", actor);
  w.add("critic", critic);
  w.add("optimizer", optimizer);
  w.add("rng", rng);
  w.set_counter("updates", updates);
}

inline void load_actor_critic(const nn::CheckpointReader& r, nn::Sequential& actor,
                              nn::Sequential& critic, nn::Optimizer& optimizer, nn::Rng& rng,
                              std::uint64_t& updates) {
  nn::Restore(r)
      .network("actor", actor)
      .network("critic", critic)
      .optimizer("optimizer", optimizer, actor_critic_parameters(actor, critic))
      .rng("rng", rng)
      .counter("updates", updates)
      .apply();
}

}  // namespace svc::agent
