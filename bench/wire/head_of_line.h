// Head-of-line blocking: how long a light client waits while a heavy one is served. A
// lock-step client steps one 12 x 12 env and times every step, alone and beside each of two
// heavy clients: (a) a loop of make 512 x 512, reset, render (cell_px 8, PNG) and close;
// (b) steps of 4096 copies of 100 x 100 a request. Each heavy client does the same fixed
// work alone and beside the light one, so its throughput ratio is the ratio of its times.
#pragma once

#include <string>

namespace svc::bench {

struct Latency {
  long samples = 0;
  double p50_ms = 0, p99_ms = 0, max_ms = 0;
};

struct HeavyRun {
  double alone_per_s = 0, beside_per_s = 0;  // iterations (a) or env steps (b) a second
  Latency light;                             // the light client's steps meanwhile
};

struct HeadOfLine {
  Latency light_alone;
  HeavyRun render_loop;  // (a)
  HeavyRun big_steps;    // (b)
};

struct HeadOfLineWork {
  int render_loops = 4;      // (a) iterations per measurement
  int big_steps = 150;       // (b) requests per measurement
  double light_alone_s = 4;  // how long the light client steps alone
};

// Runs the scenario against the server at `endpoint` (which must allow 4096 copies in one
// handle), printing each phase as it ends.
HeadOfLine measure_head_of_line(const std::string& endpoint, const HeadOfLineWork& work);

}  // namespace svc::bench
