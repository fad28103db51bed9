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
// The last three cases play the small full task (16 x 16 maps, walls end the episode, STOP):
// the explored map against the window alone, the residual over the compass against the
// compass agent, and the explored map without the compass against itself untrained.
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

std::string temp_checkpoint(const std::string& name) {
  return (std::filesystem::temp_directory_path() /
          ("svc_learning_" + name + "_" + std::to_string(::getpid()) + ".ckpt"))
      .string();
}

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
  o.save = temp_checkpoint(algo);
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

// The small full task: 16 x 16 paper maps under the world's defaults (a wall ends the
// episode, 20000 steps), for `algo` with the STOP action and full-task a2c's parameters.
RunOptions small_full_task(const test::LocalServer& server, const std::string& algo) {
  RunOptions o = server.options(algo);
  o.config.set_height(16);
  o.config.set_width(16);
  o.config.set_max_steps(20000);
  o.config.set_collision(svc::v1::COLLISION_TERMINATE);
  if (algo == "a2c")
    for (const char* p : {"with_stop=1", "n_steps=16", "gae_lambda=0.95", "lr_decay=1"})
      o.parameters.set(p);
  o.envs = 16;
  o.seed = 1;
  return o;
}

std::vector<EpisodeResult> held_out(RunOptions e, const std::string& load, std::ostream& out) {
  e.load = load;
  e.episodes = kEpisodes;
  e.seed = kHeldOutSeed;
  return run_eval(e, out);
}

// The share of episodes ended by the agent's own STOP with the map done (at least 95 % of
// the dirt cleaned; some dirt is walled in).
double done_stops(const std::vector<EpisodeResult>& results) {
  double done = 0;
  for (const EpisodeResult& x : results) {
    const bool stopped = x.info.steps < 20000 && x.info.collisions == 0;
    if (stopped && x.info.dirt_cleaned >= 0.95) done += 1.0 / results.size();
  }
  return done;
}

}  // namespace

// Seeds 1-5: 0.829 0.764 0.756 0.791 0.763 (mean 0.781, sd 0.030); untrained 0.532, random
// 0.458. Bar 0.652: 4.3 sd below the mean, 0.10 below the worst seed.
TEST_CASE("a2c cleans clearly more than itself untrained and the random walk", "[learning]") {
  check_learns("a2c", 400000, 16, 0.12, 0.19);
}

// Seeds 1-5 (ppo's 2 epochs): 0.861 0.882 0.875 0.894 0.901 (mean 0.883, sd 0.016); untrained
// 0.534. Bar 0.834: 3.1 sd below the mean, 0.03 below the worst seed - seed 1, the one
// trained here, which every x86-64 machine trains bit for bit alike (the fixed ISA level).
// (CleanRL's 4 epochs: 0.899 0.924 0.896 0.903 0.892, mean 0.903.)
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
    RunOptions o = small_full_task(server, "a2c");
    if (memory) {
      o.config.set_observation(svc::v1::OBSERVATION_MODE_MEMORY);
      o.config.set_memory_compass(1);
    }
    o.parameters.set("ent_coef=0.02");
    o.steps = 600000;
    o.save = temp_checkpoint("memory" + std::to_string(memory));
    std::ostringstream out;
    run_train(o, out);
    const std::vector<EpisodeResult> results = held_out(o, o.save, out);
    std::filesystem::remove(o.save);
    UNSCOPED_INFO(out.str());
    return Outcome{mean_metric(results, "dirt_cleaned"), done_stops(results)};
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

// What learning adds to the compass. The residual policy over the compass (compass_prior=3,
// one level of the explored map and the compass) with the isolation shaping, trained on the
// small full task, against the compass agent - which follows exactly that prior - on the
// same held-out maps: it must be more efficient (the compass takes a nearest known dirt cell,
// leaving lone cells behind for a trip back) and clean as much. Seeds 1-5
// (scripts/learning_spread, case a2c-residual): efficiency 0.654 0.655 0.656 0.658 0.654
// (mean 0.655, sd 0.002) against the compass agent's 0.628, dirt_cleaned 0.993-0.994 against
// 0.994. Bar: 0.015 above the compass agent, 0.011 below the worst seed's margin (5.5 sd).
// Without the shaping the residual is less efficient than the compass (0.611 after 2 M).
TEST_CASE("a2c over the compass is more efficient than the compass agent it starts from",
          "[learning]") {
  test::LocalServer server;
  RunOptions o = small_full_task(server, "a2c");
  o.config.set_observation(svc::v1::OBSERVATION_MODE_MEMORY);
  o.config.set_memory_levels(1);
  o.config.set_memory_compass(1);
  std::ostringstream out;
  RunOptions c = o;
  c.algo = "compass";
  c.parameters = {};
  const std::vector<EpisodeResult> compass = held_out(c, "", out);
  for (const char* p : {"ent_coef=0.001", "compass_prior=3", "isolation_shaping=4"})
    o.parameters.set(p);
  o.steps = 1000000;
  o.save = temp_checkpoint("residual");
  run_train(o, out);
  const std::vector<EpisodeResult> learned = held_out(o, o.save, out);
  std::filesystem::remove(o.save);
  UNSCOPED_INFO(out.str());
  const double eff = mean_metric(learned, "efficiency"),
               dirt = mean_metric(learned, "dirt_cleaned");
  const double compass_eff = mean_metric(compass, "efficiency");
  const double compass_dirt = mean_metric(compass, "dirt_cleaned");
  std::printf(
      "learning a2c residual 16x16 full task, 1M steps: efficiency %.3f, dirt_cleaned %.3f, done "
      "STOPs %.2f; compass agent %.3f, %.3f, %.2f\n",
      eff, dirt, done_stops(learned), compass_eff, compass_dirt, done_stops(compass));
  CAPTURE(eff, dirt, compass_eff, compass_dirt);
  REQUIRE(eff >= compass_eff + 0.015);
  REQUIRE(dirt >= compass_dirt - 0.01);
}

// A learner that needs no planner: a2c on the explored map at four levels and its summaries,
// no compass planes and no prior, against itself untrained (which STOPs within a few steps)
// on the same held-out maps. At this budget it cleans most of the dirt but has not learned
// when the map is done (STOPs with the map done: 0-0.016 of the episodes), so the bar is on
// the dirt. Seeds 1-5 (scripts/learning_spread, case a2c-no-compass): 0.797 0.783 0.818
// 0.827 0.807 (mean 0.806, sd 0.017); untrained 0.013. Bar: untrained + 0.6, 11 sd below the
// mean and 0.17 below the worst seed.
TEST_CASE("a2c without the compass cleans most of the dirt, untrained it does not", "[learning]") {
  test::LocalServer server;
  RunOptions o = small_full_task(server, "a2c");
  o.config.set_observation(svc::v1::OBSERVATION_MODE_MEMORY);
  o.config.set_memory_compass(0);
  o.parameters.set("ent_coef=0.02");
  std::ostringstream out;
  const double untrained = mean_metric(held_out(o, "", out), "dirt_cleaned");
  o.steps = 600000;
  o.save = temp_checkpoint("no_compass");
  run_train(o, out);
  const std::vector<EpisodeResult> learned = held_out(o, o.save, out);
  std::filesystem::remove(o.save);
  UNSCOPED_INFO(out.str());
  const double dirt = mean_metric(learned, "dirt_cleaned");
  std::printf(
      "learning a2c without the compass 16x16 full task, 600k steps: dirt_cleaned %.3f, done "
      "STOPs %.2f; untrained %.3f\n",
      dirt, done_stops(learned), untrained);
  CAPTURE(dirt, untrained);
  REQUIRE(dirt >= untrained + 0.6);
}
