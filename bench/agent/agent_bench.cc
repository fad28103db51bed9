// agent_bench: environment steps/s and gradient updates/s while training each algorithm,
// with 1, 16 and 64 copies, against a svc-server it starts on a free loopback port. The
// random agent learns nothing: its rate is the server's and the wire's, the ceiling of every
// learner, so each learner's line also gives its share of that ceiling at the same copies.
// Then every agent at 16 copies on the tasks of scripts/compare_agents, each learner with its
// LEARNERS row there (the parameters the comparison trains it with): the horizon task's
// 100x100 maps, and the full task's observation (memory, one level, compass, STOP) on the
// 16x16 maps of its curriculum's first stage and the 100x100 maps of its last; each of these
// measured after 2000 steps (svc-a2c's warmup), by resuming their checkpoint.
// Prints one line per run, then one JSON object (the 16-copy figures as the headline).
// a2c, ppo and reinforce train with the parameters scripts/compare_agents gives them (its
// LEARNERS row: a2c's A2C_HORIZON_PARAMS, the defaults for reinforce and ppo), so the figures are
// those of the trainings the comparison runs, not of lighter settings.
//
//   agent_bench [--seconds S] [--server PATH] [--only NAME]... [--pairs N]
//
// --only (repeatable) runs just the lines whose label (the algorithm, or algorithm-task)
// starts with one of the NAMEs. --pairs N adds each learner's share of the random walk at
// 16 copies from N runs taken in turn with it (the median; run_pairs below).
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "json_line.h"
#include "run.h"
#include "server_process.h"

namespace {

// scripts/compare_agents' A2C_HORIZON_PARAMS (the horizon task's a2c row): keep the two in
// step.
const std::vector<std::string> kA2cHorizonRow = {"n_steps=16", "gae_lambda=0.95", "ent_coef=0.02",
                                                 "lr_decay=1", "update_lag=1"};

void set_learners_row(const std::string& algo, svc::agent::Parameters& p) {
  if (algo == "a2c")
    for (const auto& a : kA2cHorizonRow) p.set(a);
}

bool selected(const std::vector<std::string>& only, const std::string& label) {
  return only.empty() || std::any_of(only.begin(), only.end(), [&](const std::string& name) {
           return label.rfind(name, 0) == 0;
         });
}

std::string json_key(std::string label) {
  for (auto& c : label)
    if (c == '-') c = '_';
  return label;
}

// A task of scripts/compare_agents on maps of one size.
struct Task {
  std::string name;
  int side;
  bool
      full;  // the full task (memory observation, STOP, the world's episode), else the horizon task
};

// scripts/compare_agents' settings of `task` (TASKS, FULL_SETS) and `algo`'s LEARNERS row
// there (ppo has none: its defaults). Kept by hand: a change there belongs here too.
void set_task(const Task& task, const std::string& algo, svc::agent::RunOptions& o) {
  o.config.set_height(task.side);
  o.config.set_width(task.side);
  auto& p = o.parameters;
  const std::vector<std::string> svc_a2c = {"dropout=0", "actor_lr=3e-4", "replay_ratio=0.5"};
  std::vector<std::string> row;
  if (!task.full) {
    o.config.set_max_steps(1000);
    o.config.set_collision(svc::v1::COLLISION_BUMP);
    if (algo == "a2c") row = kA2cHorizonRow;
    if (algo == "svc-a2c") row = svc_a2c;
  } else {
    o.config.set_observation(svc::v1::OBSERVATION_MODE_MEMORY);
    o.config.set_memory_levels(1);
    o.config.set_memory_compass(1);
    if (algo != "random") row = {"with_stop=1"};
    if (algo == "a2c")
      row.insert(row.end(), {"n_steps=16", "gae_lambda=0.95", "ent_coef=0.001", "lr_decay=1",
                             "compass_prior=3", "isolation_shaping=6"});
    if (algo == "svc-a2c") row.insert(row.end(), svc_a2c.begin(), svc_a2c.end());
  }
  for (const auto& assignment : row) p.set(assignment);
}

// One training of `algo` on the 12 x 12 loop with `envs` copies, lasting about `seconds`: a
// first short run measures the rate, the real one is sized from it.
svc::agent::Progress train_small(const std::string& endpoint, const std::string& algo, int envs,
                                 double seconds) {
  svc::agent::RunOptions o;
  o.algo = algo;
  o.connect = {endpoint};
  o.envs = envs;
  set_learners_row(algo, o.parameters);
  o.config.set_height(12);
  o.config.set_width(12);
  o.config.set_max_steps(200);
  o.config.set_collision(svc::v1::COLLISION_BUMP);
  o.report_every_s = 1e9;
  o.steps = 2000;
  std::ostringstream sink;
  const double rate = std::max(100.0, svc::agent::run_train(o, sink).steps_per_s);
  o.steps = static_cast<std::uint64_t>(rate * seconds);
  return svc::agent::run_train(o, sink);
}

// --pairs N: each learner at 16 copies on the 12 x 12 loop, N times in turn with the random
// walk; the share of the random walk's rate is the median of the N pairs' ratios. On a
// shared machine one window's rate moves by ~10 % from run to run; pairs taken in turn see
// the same load.
void run_pairs(const std::string& endpoint, double seconds, int pairs,
               const std::vector<std::string>& only, std::map<std::string, double>& json) {
  for (const std::string algo : {"a2c", "ppo", "reinforce", "svc-a2c"}) {
    if (!selected(only, algo)) continue;
    std::vector<double> ratios;
    std::printf("%-10s envs 16, in turn with random:", algo.c_str());
    for (int i = 0; i < pairs; ++i) {
      const double random = train_small(endpoint, "random", 16, seconds).steps_per_s;
      const double learner = train_small(endpoint, algo, 16, seconds).steps_per_s;
      ratios.push_back(learner / random);
      std::printf("  %.0f / %.0f = %.2f", learner, random, ratios.back());
      std::fflush(stdout);
    }
    std::sort(ratios.begin(), ratios.end());
    const std::size_t n = ratios.size();
    const double median = n % 2 ? ratios[n / 2] : (ratios[n / 2 - 1] + ratios[n / 2]) / 2;
    std::printf("  median %.2fx random\n", median);
    json[json_key(algo) + "_share_of_random_envs16_median"] = median;
  }
}

// Every agent at 16 copies on the comparison's tasks; each learner's share of the random
// walk's rate on the same task.
void run_tasks(const std::string& endpoint, double seconds, const std::vector<std::string>& only,
               std::map<std::string, double>& json) {
  const Task tasks[] = {{"horizon100", 100, false}, {"full16", 16, true}, {"full100", 100, true}};
  constexpr int kEnvs = 16;
  for (const Task& task : tasks) {
    double random_rate = 0;
    for (const std::string algo : {"random", "a2c", "ppo", "reinforce", "svc-a2c"}) {
      const std::string label = algo + "-" + task.name;
      if (!selected(only, label)) continue;
      svc::agent::RunOptions o;
      o.algo = algo;
      o.connect = {endpoint};
      o.envs = kEnvs;
      o.report_every_s = 1e9;
      set_task(task, algo, o);
      // A first run of 2000 steps fills svc-a2c's replay memory to its warmup (learning
      // nothing until then) and measures the rate; the measured run resumes its checkpoint,
      // so its rate is that of a learner learning from every step, without the agent's
      // construction (svc-a2c's memory: 2 x 50000 observations).
      const std::string checkpoint = (std::filesystem::temp_directory_path() /
                                      ("agent_bench_" + std::to_string(::getpid()) + ".ckpt"))
                                         .string();
      o.steps = 2000;
      o.save = checkpoint;
      std::ostringstream sink;
      const double rate = std::max(100.0, svc::agent::run_train(o, sink).steps_per_s);
      o.save.clear();
      o.resume = checkpoint;
      o.steps += static_cast<std::uint64_t>(rate * seconds);
      const auto p = svc::agent::run_train(o, sink);
      std::filesystem::remove(checkpoint);
      if (algo == "random") random_rate = p.steps_per_s;
      char share[48] = "";
      if (algo != "random" && random_rate > 0)
        std::snprintf(share, sizeof share, "  %.2fx random", p.steps_per_s / random_rate);
      std::printf(
          "%-20s envs %2d: %10.0f env steps/s  %8.1f updates/s  (%llu steps after the first "
          "2000)%s\n",
          label.c_str(), kEnvs, p.steps_per_s, p.updates_per_s,
          static_cast<unsigned long long>(p.steps - 2000), share);
      std::fflush(stdout);
      json[json_key(label) + "_train_steps_per_s_envs16"] = p.steps_per_s;
      json[json_key(label) + "_updates_per_s_envs16"] = p.updates_per_s;
    }
  }
}

}  // namespace

int main(int argc, char** argv) {
  double seconds = 5.0;
  std::string server = SVC_SERVER_BINARY;
  std::vector<std::string> only;
  int pairs = 0;
  CLI::App app{"agent_bench: each agent's training rate against a local svc-server"};
  app.add_option("--seconds", seconds, "each run's length")->check(CLI::PositiveNumber);
  app.add_option("--server", server, "the svc-server binary to start")->check(CLI::ExistingFile);
  app.add_option("--only", only, "run only the lines whose label starts with NAME (repeatable)")
      ->take_all();
  app.add_option("--pairs", pairs, "each learner's share of the random walk from N runs in turn")
      ->check(CLI::NonNegativeNumber);
  CLI11_PARSE(app, argc, argv);
  svc::testing::ServerProcess process(server, {"--log-level", "warn"});
  std::map<std::string, double> json;
  for (const std::string algo : {"random", "a2c", "ppo", "reinforce", "svc-a2c"}) {
    for (int envs : {1, 16, 64}) {
      if (!selected(only, algo)) continue;
      const auto p = train_small(process.endpoint(), algo, envs, seconds);
      const std::string ceiling = "random_train_steps_per_s_envs" + std::to_string(envs);
      char share[48] = "";
      if (algo != "random" && json.count(ceiling))
        std::snprintf(share, sizeof share, "  %.2fx random", p.steps_per_s / json[ceiling]);
      std::printf("%-10s envs %2d: %10.0f env steps/s  %8.1f updates/s  (%llu steps in %.1f s)%s\n",
                  algo.c_str(), envs, p.steps_per_s, p.updates_per_s,
                  static_cast<unsigned long long>(p.steps), p.seconds, share);
      std::fflush(stdout);
      std::string key = algo;
      for (auto& c : key)
        if (c == '-') c = '_';
      json[key + "_train_steps_per_s_envs" + std::to_string(envs)] = p.steps_per_s;
      json[key + "_updates_per_s_envs" + std::to_string(envs)] = p.updates_per_s;
      if (envs == 16) json[key + "_train_steps_per_s"] = p.steps_per_s;
    }
  }
  run_tasks(process.endpoint(), seconds, only, json);
  if (pairs > 0) run_pairs(process.endpoint(), seconds, pairs, only, json);
  svc::bench::print_json_line(json);
  return 0;
}
