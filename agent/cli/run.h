// What `svc-agent train` and `svc-agent eval` do, apart from parsing the command line, so
// tests and the benchmark can run them in-process.
#pragma once

#include <atomic>
#include <cstdint>
#include <iosfwd>
#include <string>
#include <vector>

#include "svc/agent/evaluator.h"
#include "svc/agent/parameters.h"
#include "svc/agent/registry.h"
#include "svc/agent/trainer.h"

namespace svc::agent {

struct RunOptions {
  std::string algo = "random";
  std::vector<std::string> connect = {"tcp://127.0.0.1:5555"};
  int envs = 1;
  std::uint64_t seed = 0;
  v1::EnvConfig config;
  Parameters parameters;
  // train
  std::uint64_t steps = 100000;
  std::string save, log, load;
  double report_every_s = 5.0;
  // eval
  int episodes = 10;
  bool deterministic = false;  // argmax actions instead of samples
  std::string csv;
  std::string record;        // film the episode of `seed` to this GIF or video
  int record_frames = 2000;  // at most this many frames
};

// A registry holding the built-in agents.
Registry& default_registry();

// Trains and, with `save`, writes the checkpoint (also when interrupted). Progress lines go to
// `out`, the same to the `log` CSV.
Progress run_train(const RunOptions& options, std::ostream& out,
                   const std::atomic<bool>* interrupted = nullptr);

// Evaluates (from `load` when given: its algorithm must be `algo`), writes the `csv` and
// prints the summary to `out`; with `record`, also films the episode of `seed`.
std::vector<EpisodeResult> run_eval(const RunOptions& options, std::ostream& out);

}  // namespace svc::agent
