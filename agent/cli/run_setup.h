// What training, evaluation and the filming of an episode each set up before their work: the
// client options, the checkpoint, the agent, and the output files checked up front.
#pragma once

#include <memory>
#include <string>

#include "run.h"
#include "svc/client/client.h"
#include "svc/nn/checkpoint.h"

namespace svc::agent {

// The name the client gives the server is "svc-agent <algo>" and `role` (" (recording)").
ClientOptions client_options(const RunOptions& o, const std::string& role = "");

// The agent, fresh or from a checkpoint whose algorithm and observation must match.
// `used` receives the parameters in force (each agent's defaults included), for checkpoints.
std::unique_ptr<Agent> make_agent(const RunOptions& o, const v1::EnvSpec& spec, int copies,
                                  const nn::CheckpointReader* reader, Parameters* used = nullptr);

// An output file (`flag` names it) checked before the work that fills it: a run must not
// train for an hour, or evaluate every episode, to fail on a path at the end.
void check_writable(const std::string& path, const std::string& flag);

// None for an empty path: the run starts fresh.
std::unique_ptr<nn::CheckpointReader> read_checkpoint(const std::string& path);

}  // namespace svc::agent
