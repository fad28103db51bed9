// client_rate: the C++ client's batched steps against a running svc-server, in windows its
// caller asks for on stdin, so that a benchmark of another client (client_bench.py, the
// Python one) takes its windows in turn with these: one server, one machine load, one ratio.
//   client_rate ENDPOINT COPIES
// prints "ready" once its handle is made and reset; then, for each line "window MS", steps
// for MS milliseconds and prints "STEPS_PER_S CPU_US_PER_REQUEST" (env steps/s, and the CPU
// time this process spent per request); "quit" or end of input ends it.
#include <time.h>

#include <chrono>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <iostream>
#include <string>
#include <vector>

#include "moves.h"
#include "svc/client/client.h"

namespace {

double cpu_seconds() {
  timespec t{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
  return double(t.tv_sec) + double(t.tv_nsec) * 1e-9;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 3) {
    std::fprintf(stderr, "usage: client_rate ENDPOINT COPIES\n");
    return 2;
  }
  const int copies = std::atoi(argv[2]);
  svc::Client client(argv[1]);
  const svc::v1::EnvConfig config;  // the world's defaults (docs/world.md, Configuration), as
                                    // wire_bench and client_bench.py
  const std::uint64_t handle = client.make(config, copies, 100).handle;
  client.reset(handle);
  const auto actions = svc::bench::move_cycle(copies);  // client_bench.py's moves too
  svc::Batch batch;                                     // reused, as a training loop does
  long k = 0;
  std::printf("ready\n");
  std::fflush(stdout);
  std::string command;
  long ms = 0;
  while (std::cin >> command && command == "window" && std::cin >> ms) {
    using Clock = std::chrono::steady_clock;
    const auto start = Clock::now();
    const double cpu0 = cpu_seconds();
    long n = 0;
    while (Clock::now() - start < std::chrono::milliseconds(ms)) {
      client.step(handle, actions[k++ & 7], batch);
      ++n;
    }
    const double seconds = std::chrono::duration<double>(Clock::now() - start).count();
    std::printf("%.0f %.1f\n", double(n) * copies / seconds, (cpu_seconds() - cpu0) * 1e6 / n);
    std::fflush(stdout);
  }
  client.close(handle);
  return 0;
}
