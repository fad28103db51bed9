// A random agent: one episode against an svc-server, then the paper's measures of it.
//   svc_random_agent [endpoint] [key=value ...]   e.g. svc_random_agent tcp://127.0.0.1:5555
//   height=20 width=20
#include <cstdio>
#include <exception>
#include <random>
#include <string>
#include <vector>

#include "svc/client/client.h"

int main(int argc, char** argv) {
  std::string endpoint = "tcp://127.0.0.1:5555";
  svc::v1::EnvConfig config;
  try {
    for (int i = 1; i < argc; ++i) {
      const std::string arg = argv[i];
      const auto eq = arg.find('=');
      if (eq == std::string::npos) {
        endpoint = arg;
      } else {
        svc::set_config_field(config, arg.substr(0, eq), arg.substr(eq + 1));
      }
    }
    svc::Client client(endpoint);
    std::printf("connected to svc-server %s at %s\n", client.hello().server_version().c_str(),
                endpoint.c_str());
    const svc::Made env = client.make(config, 1, /*seed=*/42, svc::v1::AUTORESET_MODE_DISABLED);
    svc::Batch batch = client.reset(env.handle);
    std::mt19937 rng(42);
    // Moves only: a random STOP would end the episode within a few steps.
    std::uniform_int_distribution<int> move(0, 3);
    std::vector<std::uint8_t> action(1);
    while (!batch.terminated[0] && !batch.truncated[0]) {
      action[0] = static_cast<std::uint8_t>(move(rng));
      batch = client.step(env.handle, action);
    }
    const svc::Info& info = batch.infos[0];
    std::printf(
        "episode %s after %u steps: return %.1f, cleaned %u of %u dirt cells (%.1f %%), "
        "efficiency %.3f, wasted moves %u, coverage %.1f %%\n",
        batch.terminated[0] ? "terminated" : "truncated", info.steps, info.episode_return,
        info.cleaned, info.initial_dirt, 100 * info.dirt_cleaned, info.efficiency,
        info.wasted_moves, 100 * info.coverage);
    client.close(env.handle);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "svc_random_agent: %s\n", e.what());
    return 1;
  }
  return 0;
}
