// What the simulator library computes, for the Python tests to compare with what the Python
// client receives from svc-server: a VectorEnv in process, configured by field name, stepped
// with the actions read from stdin (num_copies bytes a step), writing to stdout the reset's
// observations, then per step the observations, one byte per copy (1: the copy ended and its
// final observation follows) and the final observations of the copies that ended.
//
//   svc-sim-trace COPIES SEED AUTORESET [NAME=VALUE ...] < actions > trace
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <stdexcept>
#include <string>
#include <vector>

#include "svc/sim/vector_env.h"

namespace {

svc::sim::Autoreset autoreset_mode(const std::string& name) {
  if (name == "next_step") return svc::sim::Autoreset::kNextStep;
  if (name == "same_step") return svc::sim::Autoreset::kSameStep;
  if (name == "disabled") return svc::sim::Autoreset::kDisabled;
  throw std::invalid_argument("autoreset: next_step, same_step or disabled, not " + name);
}

void put(std::span<const std::uint8_t> bytes) {
  if (std::fwrite(bytes.data(), 1, bytes.size(), stdout) != bytes.size()) std::exit(2);
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 4) {
    std::fprintf(stderr, "usage: %s COPIES SEED AUTORESET [NAME=VALUE ...]\n", argv[0]);
    return 2;
  }
  try {
    svc::sim::Config config;
    for (int i = 4; i < argc; ++i) {
      const std::string arg = argv[i];
      const auto eq = arg.find('=');
      if (eq == std::string::npos) throw std::invalid_argument("expected NAME=VALUE: " + arg);
      config.set(arg.substr(0, eq), arg.substr(eq + 1));
    }
    const int copies = std::stoi(argv[1]);
    svc::sim::VectorEnv env(config, copies, std::stoull(argv[2]), autoreset_mode(argv[3]));
    env.reset();
    put(env.observations());
    std::vector<std::uint8_t> actions(copies);
    while (std::fread(actions.data(), 1, actions.size(), stdin) == actions.size()) {
      env.step(actions);
      put(env.observations());
      std::vector<std::uint8_t> ended(copies, 0);
      for (int i : env.final_copies()) ended[i] = 1;
      put(ended);
      for (int i : env.final_copies()) put(env.final_observation(i));
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "svc-sim-trace: %s\n", e.what());
    return 1;
  }
  return 0;
}
