// What svc-agent's checkpoints hold beside the agent's own state (Agent::save): metadata
// naming the algorithm, its parameters and the environment it was trained on, and the
// training run's progress, which `svc-agent train --resume` continues.
#pragma once

#include <cstdint>
#include <string>

#include "svc/agent/agent.h"
#include "svc/agent/parameters.h"
#include "svc/agent/trainer.h"
#include "svc/nn/checkpoint.h"
#include "svc/v1/svc.pb.h"

namespace svc::agent {

struct RunOptions;

// The settings of the run a checkpoint came from: what --resume takes unless told otherwise.
struct RunSettings {
  std::string algo;
  int envs = 1;
  std::uint64_t seed = 0;
  std::uint64_t target_steps = 0;
  v1::EnvConfig config;  // as the run asked for it (a map file's bytes included)
};

// "4x11x11": the observation shape a checkpoint's networks were built for.
std::string shape_text(const v1::EnvSpec& spec);

// Writes `options.save` atomically. `state` is null for a checkpoint outside a training run.
void save_training_checkpoint(const RunOptions& options, Agent& agent, const v1::EnvSpec& spec,
                              const Parameters& parameters, const RunState* state);

// Throw nn::CheckpointError when the checkpoint was not written by a training run.
RunState run_state_of(const nn::CheckpointReader& reader);
RunSettings run_settings_of(const nn::CheckpointReader& reader);

}  // namespace svc::agent
