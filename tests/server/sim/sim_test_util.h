// Small helpers shared by the simulator's tests: worlds built from text maps, so a test
// reads like the situation it checks.
#pragma once

#include <string>

#include "svc/sim/config.h"
#include "svc/sim/env.h"

namespace svc::sim::test {

// A configuration for the file generator with `text` as the map.
inline Config text_map_config(const std::string& text) {
  Config config;
  config.generator = Generator::kFile;
  config.map_data = text;
  return config;
}

// Sums the reward of a sequence of actions, stopping at the episode's end.
inline double run(Env& env, std::initializer_list<int> actions) {
  double total = 0;
  for (int a : actions) {
    const StepOutcome out = env.step(a);
    total += out.reward;
    if (out.terminated || out.truncated) break;
  }
  return total;
}

inline constexpr int kUp = 0, kLeft = 1, kRight = 2, kDown = 3, kStop = 4;

}  // namespace svc::sim::test
