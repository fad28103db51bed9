// step_loop: a fixed number of batched steps against a running server, and nothing else, for
// counting what a step costs each side under callgrind (scripts/wire_instructions.sh), which
// this shared machine's load cannot change as it changes times.
//   step_loop ENDPOINT COPIES STEPS
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "moves.h"
#include "svc/client/client.h"

int main(int argc, char** argv) {
  if (argc != 4) {
    std::fprintf(stderr, "usage: step_loop ENDPOINT COPIES STEPS\n");
    return 2;
  }
  const int copies = std::atoi(argv[2]);
  const long steps = std::atol(argv[3]);
  svc::Client client(argv[1]);
  svc::v1::EnvConfig config;
  config.set_collision(svc::v1::COLLISION_BUMP);  // long episodes: steps, not resets
  const std::uint64_t handle = client.make(config, copies, 100).handle;
  client.reset(handle);
  const auto actions = svc::bench::move_cycle(copies);
  svc::Batch batch;  // reused, as a training loop does
  for (long i = 0; i < steps; ++i) client.step(handle, actions[i & 7], batch);
  std::printf("%ld steps of %d copies\n", steps, copies);
  return 0;
}
