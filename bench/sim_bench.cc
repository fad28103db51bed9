// Simulator throughput on the paper's 100x100 map: single-env steps/s with the default
// observation computed every step, reset time, and vector-env steps/s; then the same single-env
// figures with the memory observation, for a random walk and for straight runs,
// which see new cells more often. Random moves in `collision: bump` mode, so a random walk is
// not ended by its first wall. Single-env figures copy the observation out after every step,
// as a server does into its reply: a simulator that put work off until the observation is read
// would be measured with that work done. Beside each single-env rate, the same per second of
// this process's CPU time: on a shared machine the wall clock counts the other jobs' turns.
#include <chrono>
#include <cstdio>
#include <cstring>
#include <ctime>
#include <string>
#include <vector>

#include "svc/sim/env.h"
#include "svc/sim/random.h"
#include "svc/sim/vector_env.h"

namespace {

using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

// Random moves drawn before timing, so the benchmark measures the simulator, not the RNG.
std::vector<std::uint8_t> random_moves(std::size_t n, std::uint64_t seed) {
  svc::sim::Random rng(seed);
  std::vector<std::uint8_t> moves(n);
  for (auto& m : moves) m = static_cast<std::uint8_t>(rng.below(4));
  return moves;
}

// Runs of one direction, 1..8 moves long: a walk that keeps reaching unexplored cells.
std::vector<std::uint8_t> straight_runs(std::size_t n, std::uint64_t seed) {
  svc::sim::Random rng(seed);
  std::vector<std::uint8_t> moves(n);
  for (std::size_t i = 0; i < n;) {
    const auto direction = static_cast<std::uint8_t>(rng.below(4));
    for (std::uint32_t k = rng.below(8) + 1; k > 0 && i < n; --k) moves[i++] = direction;
  }
  return moves;
}

svc::sim::Config bench_config() {
  svc::sim::Config config;  // the defaults: 100x100 paper map, gray 4x11x11
  config.collision = svc::sim::Collision::kBump;
  return config;
}

struct SingleEnvFigures {
  double steps_per_s = 0;
  double reset_us = 0;
};

// One environment stepped `steps` times (reset when an episode ends), then `resets` resets.
SingleEnvFigures measure_single(const svc::sim::Config& config,
                                const std::vector<std::uint8_t>& moves, std::uint64_t steps,
                                int n_resets, const char* label);

// Keeps the optimiser from dropping the work.
volatile std::uint64_t sink = 0;

}  // namespace

int main(int argc, char** argv) {
  const double scale = argc > 1 ? std::stod(argv[1]) : 1.0;  // shorter runs: sim_bench 0.1
  const svc::sim::Config config = bench_config();
  const auto moves = random_moves(1 << 20, 7);
  const std::size_t mask = moves.size() - 1;

  const SingleEnvFigures gray =
      measure_single(config, moves, static_cast<std::uint64_t>(20'000'000 * scale),
                     static_cast<int>(20'000 * scale) + 1, "single env");
  const double steps_per_s = gray.steps_per_s;
  const double reset_us = gray.reset_us;

  svc::sim::Config memory_config = config;
  memory_config.observation = svc::sim::ObservationMode::kMemory;  // memory_levels 4: 26x11x11
  const SingleEnvFigures memory =
      measure_single(memory_config, moves, static_cast<std::uint64_t>(10'000'000 * scale),
                     static_cast<int>(10'000 * scale) + 1, "memory, random walk");
  const SingleEnvFigures memory_runs =
      measure_single(memory_config, straight_runs(moves.size(), 8),
                     static_cast<std::uint64_t>(10'000'000 * scale), 1, "memory, straight runs");
  // The compass searches the explored map after every move: its price, on the same walks.
  svc::sim::Config compass_config = memory_config;
  compass_config.memory_compass = 1;
  const SingleEnvFigures compass =
      measure_single(compass_config, moves, static_cast<std::uint64_t>(2'000'000 * scale),
                     static_cast<int>(2'000 * scale) + 1, "memory + compass, random walk");
  const SingleEnvFigures compass_runs = measure_single(
      compass_config, straight_runs(moves.size(), 8), static_cast<std::uint64_t>(2'000'000 * scale),
      1, "memory + compass, straight runs");

  // Vector environments; resets (next_step autoreset) included.
  std::string json_vec;
  double vec256 = 0;
  for (int n : {1, 64, 256}) {
    svc::sim::VectorEnv vec(config, n, 100);
    vec.reset();
    const auto calls = static_cast<std::uint64_t>(20'000'000 * scale / n);
    std::vector<std::uint8_t> actions(n);
    std::uint64_t k = 0;
    const auto t0 = Clock::now();
    for (std::uint64_t c = 0; c < calls; ++c) {
      for (auto& a : actions) a = moves[k++ & mask];
      vec.step(actions);
    }
    const double s = seconds_since(t0);
    const double per_s = double(calls) * n / s;
    sink = sink + vec.observations()[0];
    std::printf("vector env N=%d: %.2f M steps/s\n", n, per_s / 1e6);
    json_vec += ", \"vector_steps_per_s_" + std::to_string(n) + "\": " + std::to_string(per_s);
    if (n == 256) vec256 = per_s;
  }
  (void)vec256;
  std::printf(
      "{\"steps_per_s\": %.0f, \"reset_us\": %.2f%s, \"memory_steps_per_s\": %.0f, "
      "\"memory_reset_us\": %.2f, \"memory_runs_steps_per_s\": %.0f, "
      "\"compass_steps_per_s\": %.0f, \"compass_runs_steps_per_s\": %.0f}\n",
      steps_per_s, reset_us, json_vec.c_str(), memory.steps_per_s, memory.reset_us,
      memory_runs.steps_per_s, compass.steps_per_s, compass_runs.steps_per_s);
  return 0;
}

namespace {

SingleEnvFigures measure_single(const svc::sim::Config& config,
                                const std::vector<std::uint8_t>& moves, std::uint64_t steps,
                                int n_resets, const char* label) {
  const std::size_t mask = moves.size() - 1;
  svc::sim::Env env(config, 1);
  env.reset();
  std::vector<std::uint8_t> reply(env.observation_size());
  std::uint64_t resets = 0, read = 0;
  const std::clock_t cpu0 = std::clock();
  auto t0 = Clock::now();
  for (std::uint64_t i = 0; i < steps; ++i) {
    const auto out = env.step(moves[i & mask]);
    std::memcpy(reply.data(), env.observation().data(), reply.size());
    read += reply[i % reply.size()];
    if (out.terminated || out.truncated) {
      env.reset();
      ++resets;
    }
  }
  const double step_s = seconds_since(t0);
  const double cpu_s = double(std::clock() - cpu0) / CLOCKS_PER_SEC;
  sink = sink + read;
  SingleEnvFigures f;
  f.steps_per_s = steps / step_s;
  std::printf(
      "%s: %llu steps (%llu resets) in %.3f s = %.2f M steps/s (obs %zu bytes; %.2f M per CPU "
      "second)\n",
      label, static_cast<unsigned long long>(steps), static_cast<unsigned long long>(resets),
      step_s, f.steps_per_s / 1e6, env.observation_size(), steps / cpu_s / 1e6);

  t0 = Clock::now();
  for (int i = 0; i < n_resets; ++i) env.reset();
  f.reset_us = seconds_since(t0) / n_resets * 1e6;
  sink = sink + env.stats().initial_dirt;
  if (n_resets > 1) {
    std::printf("%s reset: %d resets, %.2f us each (100x100 paper map)\n", label, n_resets,
                f.reset_us);
  }
  return f;
}

}  // namespace
