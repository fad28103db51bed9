// checkpoint_bench: what a checkpoint costs each learner - its size and the time to save it
// (serialise, CRC-32, write, fsync, rename) and to load it (read, check, restore) - so a
// --save-every interval can be chosen knowingly. svc-a2c is measured with its replay
// memory empty and full (the default 50,000 tuples), which is most of its checkpoint.
// The agents act on a svc-server it starts; prints one line per case, then one JSON object.
//
//   checkpoint_bench [--repeats N] [--dir FOLDER] [--server PATH]
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <map>
#include <string>

#include "json_line.h"
#include "run.h"
#include "server_process.h"
#include "svc/nn/checkpoint.h"

namespace {

using Clock = std::chrono::steady_clock;

double ms_since(Clock::time_point t) {
  return std::chrono::duration<double, std::milli>(Clock::now() - t).count();
}

}  // namespace

int main(int argc, char** argv) {
  int repeats = 5;
  std::string server = SVC_SERVER_BINARY, dir = std::filesystem::temp_directory_path().string();
  CLI::App app{"checkpoint_bench: each learner's checkpoint size, save and load times"};
  app.add_option("--repeats", repeats, "saves and loads a case")->check(CLI::Range(1, 100000));
  app.add_option("--dir", dir, "where the checkpoints are written")->check(CLI::ExistingDirectory);
  app.add_option("--server", server, "the svc-server binary to start")->check(CLI::ExistingFile);
  CLI11_PARSE(app, argc, argv);
  svc::testing::ServerProcess process(server, {"--log-level", "warn"});
  svc::Client client(process.endpoint());
  svc::v1::EnvConfig config;
  config.set_height(12);
  config.set_width(12);
  config.set_max_steps(200);
  config.set_collision(svc::v1::COLLISION_BUMP);
  constexpr int kCopies = 16;
  svc::RemoteVectorEnv env(client, config, kCopies, 1, svc::v1::AUTORESET_MODE_SAME_STEP);
  const std::string path = dir + "/checkpoint_bench_" + std::to_string(::getpid()) + ".ckpt";
  std::map<std::string, double> json;

  struct Case {
    std::string name, algo;
    std::vector<std::string> parameters;
    std::uint64_t fill_steps;  // vector steps observed before measuring
  };
  // The full memory is filled without learning: the warmup is the whole memory, which the
  // last observed step fills, and no learn() comes after it. Only its size matters here.
  const Case cases[] = {{"a2c", "a2c", {}, 250},
                        {"reinforce", "reinforce", {}, 250},
                        {"svc_a2c_memory_empty", "svc-a2c", {"warmup=50000"}, 0},
                        {"svc_a2c_memory_full", "svc-a2c", {"warmup=50000"}, 50000 / kCopies}};
  for (const Case& c : cases) {
    svc::agent::AgentOptions o;
    o.spec = env.spec();
    o.num_copies = kCopies;
    for (const auto& p : c.parameters) o.parameters.set(p);
    auto agent = svc::agent::default_registry().make(c.algo, o);
    agent->set_training(true);
    std::vector<std::uint8_t> current = env.reset(1).observations, next, actions(kCopies);
    for (std::uint64_t t = 0; t < c.fill_steps; ++t) {
      const svc::agent::Observations obs{current, kCopies, env.observation_size()};
      agent->act(obs, actions);
      env.send_step(actions);
      agent->learn();  // as the trainer does, while the server steps
      const svc::Batch& b = env.receive_step();
      svc::agent::where_actions_led(b, env.observation_size(), next);
      agent->observe(
          svc::agent::Transition{obs, actions, b.rewards, b.terminated, b.truncated,
                                 svc::agent::Observations{next, kCopies, env.observation_size()}});
      current = b.observations;
    }
    double save_ms = 0, load_ms = 0;
    for (int r = 0; r < repeats; ++r) {
      auto start = Clock::now();
      svc::nn::CheckpointWriter w;
      agent->save(w);
      w.save(path);
      save_ms += ms_since(start);
      start = Clock::now();
      agent->load(svc::nn::CheckpointReader(path));
      load_ms += ms_since(start);
    }
    const double mib = static_cast<double>(std::filesystem::file_size(path)) / (1024.0 * 1024.0);
    save_ms /= repeats;
    load_ms /= repeats;
    std::printf("%-22s %8.2f MiB  save %8.1f ms  load %8.1f ms\n", c.name.c_str(), mib, save_ms,
                load_ms);
    std::fflush(stdout);
    json[c.name + "_mib"] = mib;
    json[c.name + "_save_ms"] = save_ms;
    json[c.name + "_load_ms"] = load_ms;
  }
  std::filesystem::remove(path);
  svc::bench::print_json_line(json, 2);
}
