// svc-agent: train and evaluate the agents against svc-servers.
//
//   svc-agent train --algo a2c --connect tcp://127.0.0.1:5555 --steps 200000 --envs 16
//       --seed 1 --save a2c.ckpt --log a2c.csv --height 12 --width 12 --max-steps 200
//   svc-agent train --resume a2c.ckpt --log a2c.csv --steps 400000
//   svc-agent eval --algo a2c --load a2c.ckpt --episodes 100 --seed 1000 --csv eval.csv
//
// Exit codes: 0 done, 1 an error (a training run saves its checkpoint first), 2 a checkpoint
// that cannot be read or used, 3 the servers were lost and did not come back in time
// (checkpoint saved), 130 interrupted (checkpoint saved).
#include <pthread.h>

#include <CLI/CLI.hpp>
#include <atomic>
#include <csignal>
#include <cstdlib>
#include <iostream>
#include <string>
#include <thread>
#include <utility>

#include "run.h"
#include "svc/agent/resilient_vector_env.h"
#include "svc/client/client.h"
#include "svc/nn/checkpoint.h"
#include "training_checkpoint.h"

namespace {

std::atomic<bool> g_interrupted{false};

// SIGINT and SIGTERM are blocked in every thread and taken by this one, so a signal never
// interrupts a socket call halfway: the training loop sees the flag between two steps, saves
// and exits. A second signal exits at once.
void start_signal_thread() {
  sigset_t set;
  sigemptyset(&set);
  sigaddset(&set, SIGINT);
  sigaddset(&set, SIGTERM);
  pthread_sigmask(SIG_BLOCK, &set, nullptr);
  std::thread([set] {
    for (int count = 0;; ++count) {
      int sig = 0;
      if (sigwait(&set, &sig) != 0) continue;
      if (count > 0) std::_Exit(128 + sig);
      std::cerr << "\nsignal " << sig << ": stopping after this step (again to quit now)\n";
      g_interrupted = true;
    }
  }).detach();
}

// The environment flags of one subcommand, applied to its configuration once parsed.
struct EnvFlags {
  std::string height, width, generator, max_steps, collision;
  std::vector<std::string> sets, params;
};

// One parser of --set NAME=VALUE, for applying the flags and for naming a refused map file.
std::pair<std::string, std::string> set_flag(const std::string& s) {
  const auto eq = s.find('=');
  if (eq == std::string::npos) throw CLI::ValidationError("--set", "expected name=value: " + s);
  return {s.substr(0, eq), s.substr(eq + 1)};
}

// The environment flags' fields, set on `config` (the defaults, or a resumed run's).
void apply_env_flags(svc::v1::EnvConfig& config, const EnvFlags& f) {
  const std::pair<const char*, const std::string*> named[] = {{"height", &f.height},
                                                              {"width", &f.width},
                                                              {"generator", &f.generator},
                                                              {"max_steps", &f.max_steps},
                                                              {"collision", &f.collision}};
  for (const auto& [name, value] : named)
    if (!value->empty()) svc::set_config_field(config, name, *value);
  for (const auto& s : f.sets) {
    const auto [name, value] = set_flag(s);
    svc::set_config_field(config, name, value);
  }
}

// What to add to an error the server gave about config.map_data when the flags read the map
// from a file (the last --set map_file=...): the server saw only the bytes, the user named a
// file. Empty otherwise. Called once the flags have been applied, so every --set parses.
std::string refused_map_file(const std::exception& error, const EnvFlags& f) {
  const auto* refused = dynamic_cast<const svc::ServerError*>(&error);
  if (!refused || refused->field() != "config.map_data") return "";
  std::string file;
  for (const auto& s : f.sets)
    if (const auto [name, value] = set_flag(s); name == "map_file") file = value;
  return file.empty() ? "" : " (the map read from map_file '" + file + "')";
}

// --resume continues the checkpoint's run: what the command line does not say comes from it,
// field by field for the environment (--max-steps 60 changes the episodes' length and keeps
// the run's map size, generator and the rest). The map's source is one setting: a generator
// or a map file given replaces the run's pair (a file map does not go on under --generator
// paper, nor the run's generator under --set map_file=...).
void take_run_settings(svc::agent::RunOptions& o, const CLI::App& cmd, const EnvFlags& f) {
  const svc::nn::CheckpointReader reader(o.resume);
  const svc::agent::RunSettings s = svc::agent::run_settings_of(reader);
  if (cmd.count("--algo") == 0) o.algo = s.algo;
  if (cmd.count("--envs") == 0) o.envs = s.envs;
  if (cmd.count("--seed") == 0) o.seed = s.seed;
  if (cmd.count("--steps") == 0) o.steps = s.target_steps;
  svc::v1::EnvConfig given;  // only the fields the flags set (a map file read once)
  apply_env_flags(given, f);
  o.config = s.config;
  if (given.has_generator() || given.has_map_data()) {
    o.config.clear_generator();
    o.config.clear_map_data();
  }
  o.config.MergeFrom(given);
}

void add_common(CLI::App& cmd, svc::agent::RunOptions& o, EnvFlags& f) {
  cmd.add_option(
         "--algo", o.algo,
         "agent: " +
             [] {
               std::string s;
               for (const auto& n : svc::agent::default_registry().names())
                 s += (s.empty() ? "" : ", ") + n;
               return s;
             }())
      ->capture_default_str();
  cmd.add_option("--connect", o.connect,
                 "server endpoint; repeat to spread the copies over several servers")
      ->capture_default_str();
  cmd.add_option("--envs", o.envs, "environment copies in the vector handle")
      ->capture_default_str();
  cmd.add_option("--seed", o.seed, "seed of the environments (copy i: seed + i) and the agent")
      ->capture_default_str();
  cmd.add_option("--deadline", o.deadline_s, "seconds a server has to answer each request")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  cmd.add_option("--set", f.sets, "environment configuration field, name=value (svc.proto names)");
  cmd.add_option("--param", f.params, "agent hyper-parameter, name=value (docs/agents.md)");
  auto* cfg = cmd.add_option_group("environment");
  cfg->add_option("--height", f.height, "grid height in cells");
  cfg->add_option("--width", f.width, "grid width in cells");
  cfg->add_option("--generator", f.generator, "paper, rooms or file");
  cfg->add_option("--max-steps", f.max_steps, "steps after which an episode is truncated");
  cfg->add_option("--collision", f.collision, "terminate or bump");
  cmd.callback([&o, &f] {
    apply_env_flags(o.config, f);
    for (const auto& p : f.params) o.parameters.set(p);
  });
}

}  // namespace

int main(int argc, char** argv) {
  start_signal_thread();
  CLI::App app{"svc-agent: train and evaluate smart-vacuum-cleaner agents against svc-server"};
  app.require_subcommand(1);

  svc::agent::RunOptions train, eval;
  EnvFlags train_flags, eval_flags;

  auto* t = app.add_subcommand("train", "train an agent, saving a checkpoint");
  add_common(*t, train, train_flags);
  t->add_option("--steps", train.steps,
                "environment steps, all copies together, in the whole run (a resumed one too)")
      ->capture_default_str();
  t->add_option("--save", train.save,
                "checkpoint to write at the end, on SIGINT and before exiting on an error "
                "(not by a run stopped before its first step: it leaves the file as it was)");
  auto* load =
      t->add_option("--load", train.load,
                    "start a new run from this checkpoint's weights, optimiser state and update "
                    "count");
  t->add_option("--resume", train.resume,
                "continue the run of this checkpoint: its counters, optimiser and learning "
                "curve; algorithm, copies, seed, environment and --steps default to the run's, "
                "--save to this file")
      ->excludes(load);
  t->add_option("--save-every", train.save_every_s,
                "also save the checkpoint every SECONDS, atomically, as training goes")
      ->check(CLI::NonNegativeNumber);
  t->add_option("--server-wait", train.server_wait_s,
                "seconds to wait for a lost or restarting server before saving and exiting; "
                "0: do not wait")
      ->capture_default_str()
      ->check(CLI::NonNegativeNumber);
  t->add_option("--log", train.log, "CSV of the progress lines (continued by --resume)");
  t->add_option("--progress-every", train.report_every_s, "seconds between progress lines")
      ->capture_default_str();

  auto* e = app.add_subcommand("eval", "evaluate an agent on episodes of seeds seed, seed+1, ...");
  add_common(*e, eval, eval_flags);
  e->add_option("--load", eval.load, "checkpoint of a trained agent");
  e->add_option("--episodes", eval.episodes, "episodes to run")->capture_default_str();
  auto* most_likely =
      e->add_flag("--deterministic", eval.choice.most_likely,
                  "act with the most likely action (argmax) instead of a sample of the policy");
  e->add_option("--temperature", eval.choice.temperature,
                "sample the policy at this temperature: softmax(logits / T), p^(1/T) "
                "renormalised; above 1 flatter, below 1 sharper")
      ->capture_default_str()
      ->check(CLI::Range(0.001, 1000.0))
      ->excludes(most_likely);
  e->add_option("--csv", eval.csv, "CSV with one row per episode");
  e->add_option("--record", eval.record,
                "film the episode of --seed to FILE: .gif (animated), .avi (MJPG) or another "
                "video container OpenCV can write");
  e->add_option("--record-frames", eval.record_frames, "frames filmed at most")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);

  auto* l = app.add_subcommand("list", "list the agents");

  try {
    app.parse(argc, argv);
    if (l->parsed()) {
      for (const auto& n : svc::agent::default_registry().names())
        std::cout << n << "  " << svc::agent::default_registry().description(n) << "\n";
      return 0;
    }
    if (t->parsed()) {
      if (!train.resume.empty()) take_run_settings(train, *t, train_flags);
      svc::agent::run_train(train, std::cout, &g_interrupted);
    } else {
      svc::agent::run_eval(eval, std::cout);
    }
  } catch (const CLI::ParseError& err) {
    return app.exit(err);
  } catch (const svc::nn::CheckpointError& err) {
    std::cerr << "svc-agent: checkpoint error: " << err.what() << "\n";
    return 2;
  } catch (const svc::agent::ServerLostError& err) {
    std::cerr << "svc-agent: " << err.what() << "\n";
    return g_interrupted ? 130 : 3;
  } catch (const std::exception& err) {
    std::cerr << "svc-agent: " << err.what()
              << refused_map_file(err, t->parsed() ? train_flags : eval_flags) << "\n";
    return g_interrupted ? 130 : 1;
  }
  return g_interrupted ? 130 : 0;
}
