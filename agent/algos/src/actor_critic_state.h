// What a2c and ppo share of their state: a separate actor and critic, one optimiser over both
// (the actor's parameters, then the critic's), the sampling generator and the update count.
// Their rollouts in progress are not kept: a checkpoint is taken or resumed where the
// episodes in flight are cut off anyway.
#pragma once

#include <cstdint>
#include <vector>

#include "svc/checkpoint/v1/checkpoint.pb.h"
#include "svc/nn/checkpoint.h"
#include "svc/nn/gradient.h"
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

// `acting_actor`: a copy of the actor that acts while the actor learns (update_lag), or none.
inline void save_actor_critic(nn::CheckpointWriter& w, nn::Sequential& actor,
                              nn::Sequential& critic, const nn::Optimizer& optimizer,
                              const nn::Rng& rng, std::uint64_t updates,
                              nn::Sequential* acting_actor = nullptr) {
  w.add("actor", actor);
  if (acting_actor) w.add("acting_actor", *acting_actor);
  w.add("critic", critic);
  w.add("optimizer", optimizer);
  w.add("rng", rng);
  w.set_counter("updates", updates);
}

// `acting_actor`: restored too when the file has one, else a copy of the restored actor (a
// checkpoint of a run without the lag).
inline void load_actor_critic(const nn::CheckpointReader& r, nn::Sequential& actor,
                              nn::Sequential& critic, nn::Optimizer& optimizer, nn::Rng& rng,
                              std::uint64_t& updates, nn::Sequential* acting_actor = nullptr) {
  const bool has_acting = acting_actor && r.message().networks().contains("acting_actor");
  nn::Restore restore(r);
  restore.network("actor", actor);
  if (has_acting) restore.network("acting_actor", *acting_actor);
  restore.network("critic", critic)
      .optimizer("optimizer", optimizer, actor_critic_parameters(actor, critic))
      .rng("rng", rng)
      .counter("updates", updates)
      .apply();
  if (acting_actor && !has_acting) nn::copy_values(acting_actor->parameters(), actor.parameters());
}

}  // namespace svc::agent
