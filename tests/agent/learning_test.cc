// Learning tests. On 12 x 12 paper maps with 200-step episodes, each learner trains for a
// CI-sized budget and must then clean a clearly larger share of the dirt than the random
// walk on the same held-out maps (seeds 900000 + k, never used in training), measured in the
// same run.
//
// Walls are bumps here (collision: bump). Under the default (a wall ends the episode) the
// random walk dies within six steps having cleaned 4 % of the dirt, and any agent that only
// learned to avoid walls would beat it; with bumps the random walk uses all 200 steps and
// cleans about 44 %, so a learner must actually go for the dirt to win.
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
// Absolute share of the dirt, over the random walk's mean of about 0.44.
constexpr double kMargin = 0.12;

double dirt_cleaned(const test::LocalServer& server, const std::string& algo,
                    const std::string& checkpoint) {
  RunOptions e = server.options(algo);
  e.load = checkpoint;
  e.episodes = kEpisodes;
  e.envs = 16;
  e.seed = kHeldOutSeed;
  std::ostringstream out;
  const double d = mean_metric(run_eval(e, out), "dirt_cleaned");
  UNSCOPED_INFO(out.str());
  return d;
}

void check_learns(const std::string& algo, std::uint64_t steps, int envs,
                  const std::vector<std::string>& parameters = {}) {
  test::LocalServer server;
  const double random = dirt_cleaned(server, "random", "");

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
      "learning %-10s steps %llu in %.1f s (%.0f steps/s): dirt_cleaned %.3f vs random %.3f\n",
      algo.c_str(), static_cast<unsigned long long>(p.steps), p.seconds, p.steps_per_s, learned,
      random);
  CAPTURE(algo, learned, random);
  REQUIRE(learned >= random + kMargin);
}

}  // namespace

TEST_CASE("a2c cleans clearly more than the random walk", "[learning]") {
  check_learns("a2c", 400000, 16);
}

TEST_CASE("reinforce cleans clearly more than the random walk", "[learning]") {
  check_learns("reinforce", 400000, 16);
}

// The paper's agent with the departures svc_a2c.h documents (the executed action in the
// memory, exploration); dropout 0 and a faster actor to learn within the CI budget.
TEST_CASE("svc-a2c cleans clearly more than the random walk", "[learning]") {
  check_learns("svc-a2c", 60000, 4, {"dropout=0", "actor_lr=3e-4"});
}
