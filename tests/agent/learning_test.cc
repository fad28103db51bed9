// Learning tests. On 12 x 12 paper maps with 200-step episodes, each learner trains for a
// CI-sized budget and must then clean a clearly larger share of the dirt than two baselines
// measured on the same held-out maps (seeds 900000 + k, never used in training) in the same
// run: the random walk, and the same learner untrained - near-uniform over the moves its wall
// mask leaves, which alone beats the random walk (0.532 against 0.458 for a2c, ppo and
// reinforce).
//
// Walls are bumps here (collision: bump). Under the default (a wall ends the episode) the
// random walk dies within six steps having cleaned 4 % of the dirt, and any agent that only
// learned to avoid walls would beat it; with bumps the random walk uses all 200 steps and
// cleans about 46 %, so a learner must actually go for the dirt to win.
//
// Every bar is set against the seed-to-seed spread of its own training, measured with
// scripts/learning_spread (training seeds 1-5, these budgets, the same held-out maps; results
// are the same on every x86-64 machine, tests/agent/cli/isa_test.cc): each sits several
// standard deviations below the mean and below the worst of the five seeds, so no change that
// leaves learning intact makes it fail by chance.
#include <unistd.h>

#include <catch2/catch.hpp>
#include <cstdio>
#include <filesystem>
#include <sstream>

#include "server_fixture.h"
#include "summary.h"

using namespace svc::agent;

namespace {

constexpr int kEpisodes = 64;
constexpr std::uint64_t kHeldOutSeed = 900000;

double dirt_cleaned(const test::LocalServer& server, const std::string& algo,
                    const std::string& checkpoint,
                    const std::vector<std::string>& parameters = {}) {
  RunOptions e = server.options(algo);
  e.load = checkpoint;
  for (const auto& p : parameters) e.parameters.set(p);
  e.episodes = kEpisodes;
  e.envs = 16;
  e.seed = kHeldOutSeed;
  std::ostringstream out;
  const double d = mean_metric(run_eval(e, out), "dirt_cleaned");
  UNSCOPED_INFO(out.str());
  return d;
}

// The learner, trained with seed 1, must clean at least `over_untrained` more of the dirt than
// itself untrained, and `over_random` more than the random walk.
void check_learns(const std::string& algo, std::uint64_t steps, int envs, double over_untrained,
                  double over_random, const std::vector<std::string>& parameters = {}) {
  test::LocalServer server;
  const double random = dirt_cleaned(server, "random", "");
  const double untrained = dirt_cleaned(server, algo, "", parameters);

  RunOptions o = server.options(algo);
  o.steps = steps;
  o.envs = envs;
  o.seed = 1;
  for (const auto& p : parameters) o.parameters.set(p);
  o.save = (std::filesystem::temp_directory_path() /
            ("svc_learning_" + algo + "_" + std::to_string(::getpid()) + ".ckpt"))
               .string();
  std::ostringstream out;
  const Progress p = run_train(o, out);
  UNSCOPED_INFO(out.str());
  const double learned = dirt_cleaned(server, algo, o.save);
  std::filesystem::remove(o.save);

  std::printf(
      "learning %-10s steps %llu in %.1f s (%.0f steps/s): dirt_cleaned %.3f vs untrained %.3f, "
      "random %.3f\n",
      algo.c_str(), static_cast<unsigned long long>(p.steps), p.seconds, p.steps_per_s, learned,
      untrained, random);
  CAPTURE(algo, learned, untrained, random);
  REQUIRE(learned >= untrained + over_untrained);
  REQUIRE(learned >= random + over_random);
}

}  // namespace

// Seeds 1-5: 0.829 0.764 0.756 0.791 0.763 (mean 0.781, sd 0.030); untrained 0.532, random
// 0.458. Bar 0.652: 4.3 sd below the mean, 0.10 below the worst seed.
TEST_CASE("a2c cleans clearly more than itself untrained and the random walk", "[learning]") {
  check_learns("a2c", 400000, 16, 0.12, 0.19);
}

// Seeds 1-5: 0.899 0.924 0.896 0.903 0.892 (mean 0.903, sd 0.013); untrained 0.534. Bar
// 0.834: 5.3 sd below the mean, 0.06 below the worst seed.
TEST_CASE("ppo cleans clearly more than itself untrained and the random walk", "[learning]") {
  check_learns("ppo", 200000, 16, 0.30, 0.37);
}

// Seeds 1-5: 0.748 0.767 0.770 0.772 0.780 (mean 0.768, sd 0.012); untrained 0.532. Bar
// 0.702: 5.5 sd below the mean, 0.05 below the worst seed.
TEST_CASE("reinforce cleans clearly more than itself untrained and the random walk", "[learning]") {
  check_learns("reinforce", 400000, 16, 0.17, 0.24);
}

// The paper's agent with the departures svc_a2c.h documents (the executed action in the
// memory, exploration); dropout 0 and a faster actor to learn within the CI budget. It has
// no wall mask, and untrained it collapses onto pushing one way (0.216). Seeds 1-5: 0.629
// 0.694 0.736 0.722 0.661 (mean 0.688, sd 0.044). Bar 0.558: 3.0 sd below the mean, 0.07
// below the worst seed (seed 1, the one trained here).
TEST_CASE("svc-a2c cleans clearly more than itself untrained and the random walk", "[learning]") {
  check_learns("svc-a2c", 60000, 4, 0.30, 0.10, {"dropout=0", "actor_lr=3e-4"});
}

// The small full task: 16 x 16 paper maps under the world's defaults (a wall ends the
// episode, 20000 steps), STOP allowed. The same a2c with the same budget, once on the window
// only (the grey frames) and once on the memory observation with the compass, evaluated on
// the same held-out maps. With moves into walls masked, the window-only agent never dies at a
// wall and STOPs in every episode, but it cannot know when nothing is left, so it STOPs early;
// "stops more often" is therefore counted as STOPs with the map done (at least 95 % of the
// dirt cleaned; some dirt is walled in). Seeds 1-5 (scripts/learning_spread): window 0.790
// 0.819 0.814 0.773 0.778, memory 0.927 0.939 0.922 0.945 0.927 - memory ahead by 0.108 to
// 0.172 (mean 0.137, sd 0.025; bar 0.06, 3.1 sd below); done STOPs: window none, memory
// 0.47 0.50 0.36 0.56 0.48 (mean 0.475, sd 0.074; bar 0.25, 3.0 sd below). Untrained, both
// STOP within a few steps (0.016 of the dirt).
TEST_CASE("a2c with the explored map cleans clearly more and stops done more often", "[learning]") {
  test::LocalServer server;
  struct Outcome {
    double dirt_cleaned = 0, done_stops = 0;
  };
  auto train_and_evaluate = [&](bool memory) {
    RunOptions o = server.options("a2c");
    o.config.set_height(16);
    o.config.set_width(16);
    o.config.set_max_steps(20000);
    o.config.set_collision(svc::v1::COLLISION_TERMINATE);
    if (memory) {
      o.config.set_observation(svc::v1::OBSERVATION_MODE_MEMORY);
      o.config.set_memory_compass(1);
    }
    for (const char* p :
         {"with_stop=1", "n_steps=16", "gae_lambda=0.95", "ent_coef=0.02", "lr_decay=1"})
      o.parameters.set(p);
    o.envs = 16;
    o.seed = 1;
    o.steps = 600000;
    o.save =
        (std::filesystem::temp_directory_path() / ("svc_learning_memory" + std::to_string(memory) +
                                                   "_" + std::to_string(::getpid()) + ".ckpt"))
            .string();
    std::ostringstream out;
    run_train(o, out);
    RunOptions e = o;
    e.load = o.save;
    e.episodes = kEpisodes;
    e.seed = kHeldOutSeed;
    const std::vector<EpisodeResult> results = run_eval(e, out);
    std::filesystem::remove(o.save);
    UNSCOPED_INFO(out.str());
    Outcome r;
    r.dirt_cleaned = mean_metric(results, "dirt_cleaned");
    for (const EpisodeResult& x : results) {
      const bool stopped = x.info.steps < 20000 && x.info.collisions == 0;
      if (stopped && x.info.dirt_cleaned >= 0.95) r.done_stops += 1.0 / results.size();
    }
    return r;
  };
  const Outcome window = train_and_evaluate(false);
  const Outcome memory = train_and_evaluate(true);
  std::printf(
      "learning a2c 16x16 full task, 600k steps: window dirt_cleaned %.3f, done STOPs %.2f; "
      "memory + compass %.3f, %.2f\n",
      window.dirt_cleaned, window.done_stops, memory.dirt_cleaned, memory.done_stops);
  CAPTURE(window.dirt_cleaned, window.done_stops, memory.dirt_cleaned, memory.done_stops);
  REQUIRE(memory.dirt_cleaned >= window.dirt_cleaned + 0.06);
  REQUIRE(memory.done_stops >= window.done_stops + 0.25);
}
