// What `svc-agent train` and `svc-agent eval` do, apart from parsing the command line, so
// tests and the benchmark can run them in-process (train.cc, eval.cc; eval's --record: film.cc).
#pragma once

#include <atomic>
#include <cstdint>
#include <iosfwd>
#include <string>
#include <vector>

#include "svc/agent/evaluator.h"
#include "svc/agent/parameters.h"
#include "svc/agent/registry.h"  // default_registry(): main.cc and the tests reach it from here
#include "svc/agent/trainer.h"

namespace svc::agent {

struct RunOptions {
  std::string algo = "random";
  std::vector<std::string> connect = {"tcp://127.0.0.1:5555"};
  int envs = 1;
  std::uint64_t seed = 0;
  v1::EnvConfig config;
  Parameters parameters;
  double deadline_s = 10;  // of every request to a server
  // train
  std::uint64_t steps = 100000;  // the run's total (a resumed run's earlier steps included)
  std::string save, log, load;
  std::string resume;          // continue the run of this checkpoint; `save` defaults to it
  double save_every_s = 0;     // also save every this many seconds; 0: only at the end
  double server_wait_s = 300;  // wait this long for a lost server; 0: save and fail at once
  double report_every_s = 5.0;
  // eval
  int episodes = 10;
  ActionChoice choice;  // --deterministic (argmax actions) or --temperature of the samples
  std::string csv;
  std::string record;        // film the episode of `seed` to this GIF or video
  int record_frames = 2000;  // at most this many frames
};

// Trains and, with `save`, writes the checkpoint: every `save_every_s`, at the end, when
// interrupted, and before an error leaves (the error is then rethrown; a lost server is a
// ServerLostError). Progress lines go to `out`, the same to the `log` CSV. With `resume`
// the agent, its optimisers and the run's counters come from that checkpoint, the log
// continues, and training goes on to `steps` in all.
Progress run_train(const RunOptions& options, std::ostream& out,
                   const std::atomic<bool>* interrupted = nullptr);

// Evaluates (from `load` when given: its algorithm must be `algo`), writes the `csv` and
// prints the summary to `out`; with `record`, also films the episode of `seed`.
std::vector<EpisodeResult> run_eval(const RunOptions& options, std::ostream& out);

}  // namespace svc::agent
