// agent_bench: environment steps/s and gradient updates/s while training each algorithm,
// with 1, 16 and 64 copies, against a svc-server it starts on a free loopback port. The
// random agent learns nothing: its rate is the server's and the wire's, the ceiling of every
// learner, so each learner's line also gives its share of that ceiling at the same copies.
// Prints one line per run, then one JSON object (the 16-copy figures as the headline).
// a2c, ppo and reinforce train with the parameters scripts/compare_agents gives them (its
// LEARNERS row: a2c's A2C_PARAMS, the defaults for reinforce and ppo), so the figures are
// those of the trainings the comparison runs, not of lighter settings.
//
//   agent_bench [--seconds S] [--server PATH] [--algos random,a2c,...]
#include <algorithm>
#include <cstdio>
#include <cstring>
#include <map>
#include <sstream>
#include <string>

#include "json_line.h"
#include "run.h"
#include "server_process.h"

namespace {

// scripts/compare_agents' A2C_PARAMS (the horizon task's a2c row): keep the two in step.
void set_learners_row(const std::string& algo, svc::agent::Parameters& p) {
  if (algo == "a2c")
    for (const char* a : {"n_steps=16", "gae_lambda=0.95", "ent_coef=0.02", "lr_decay=1"}) p.set(a);
}

}  // namespace

int main(int argc, char** argv) {
  double seconds = 5.0;
  std::string server = SVC_SERVER_BINARY;
  std::string algos;  // empty: all of them
  for (int i = 1; i + 1 < argc; i += 2) {
    if (!std::strcmp(argv[i], "--seconds")) seconds = std::atof(argv[i + 1]);
    if (!std::strcmp(argv[i], "--server")) server = argv[i + 1];
    if (!std::strcmp(argv[i], "--algos")) algos = "," + std::string(argv[i + 1]) + ",";
  }
  svc::testing::ServerProcess process(server, {"--log-level", "warn"});
  std::map<std::string, double> json;
  for (const std::string algo : {"random", "a2c", "ppo", "reinforce", "svc-a2c"}) {
    if (!algos.empty() && algos.find("," + algo + ",") == std::string::npos) continue;
    for (int envs : {1, 16, 64}) {
      svc::agent::RunOptions o;
      o.algo = algo;
      o.connect = {process.endpoint()};
      o.envs = envs;
      set_learners_row(algo, o.parameters);
      o.config.set_height(12);
      o.config.set_width(12);
      o.config.set_max_steps(200);
      o.config.set_collision(svc::v1::COLLISION_BUMP);
      o.report_every_s = 1e9;
      // A first short run measures the rate; the real one lasts about `seconds`.
      o.steps = 2000;
      std::ostringstream sink;
      const double rate = std::max(100.0, svc::agent::run_train(o, sink).steps_per_s);
      o.steps = static_cast<std::uint64_t>(rate * seconds);
      const auto p = svc::agent::run_train(o, sink);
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
  svc::bench::print_json_line(json);
  return 0;
}
