// svc-agent train keeps what it learned: --resume continues a run (steps, updates, episodes
// and the learning-curve CSV), --save-every leaves a whole checkpoint however the process
// dies, a server killed and restarted under a run costs only the episodes in flight, and a
// server that never comes back ends the run with its checkpoint saved, within the bound.
#include <google/protobuf/util/message_differencer.h>
#include <unistd.h>

#include <catch2/catch.hpp>
#include <csignal>
#include <filesystem>
#include <fstream>
#include <memory>
#include <sstream>
#include <thread>

#include "agent_process.h"
#include "eventually.h"
#include "server_fixture.h"
#include "svc/checkpoint/v1/checkpoint.pb.h"
#include "svc/nn/checkpoint.h"
#include "training_checkpoint.h"
#include "training_log.h"

using namespace svc::agent;
using namespace std::chrono_literals;
using svc::testing::eventually;
using svc::testing::ServerProcess;
namespace fs = std::filesystem;

namespace {

std::string temp_path(const std::string& name) {
  return (fs::temp_directory_path() /
          ("svc_resume_test_" + std::to_string(::getpid()) + "_" + name))
      .string();
}

struct Row {
  double seconds;
  std::uint64_t steps, updates, episodes, dropped;
};

// The rows of a --log CSV; its header must be the one and only header.
std::vector<Row> read_log(const std::string& path) {
  std::ifstream in(path);
  std::string line;
  std::getline(in, line);
  REQUIRE(line == TrainingLog::header());
  std::vector<Row> rows;
  while (std::getline(in, line)) {
    std::vector<std::string> f;
    std::stringstream ss(line);
    for (std::string cell; std::getline(ss, cell, ',');) f.push_back(cell);
    REQUIRE(f.size() == 11);
    rows.push_back({std::stod(f[0]), std::stoull(f[1]), std::stoull(f[3]), std::stoull(f[5]),
                    std::stoull(f[9])});
  }
  return rows;
}

// Steps strictly increase, episodes, updates and seconds never go back: no jump anywhere.
void require_continuous(const std::vector<Row>& rows) {
  for (std::size_t i = 1; i < rows.size(); ++i) {
    CAPTURE(i, rows[i - 1].steps, rows[i].steps);
    REQUIRE(rows[i].steps > rows[i - 1].steps);
    REQUIRE(rows[i].episodes >= rows[i - 1].episodes);
    REQUIRE(rows[i].updates >= rows[i - 1].updates);
    REQUIRE(rows[i].seconds >= rows[i - 1].seconds);
  }
}

std::vector<std::string> train_args(const std::string& endpoint, const std::string& ckpt,
                                    std::vector<std::string> more) {
  std::vector<std::string> a = {
      "train",      "--algo",      "a2c", "--connect",        endpoint, "--height", "12", "--width",
      "12",         "--max-steps", "200", "--collision",      "bump",   "--envs",   "4",  "--steps",
      "1000000000", "--save",      ckpt,  "--progress-every", "0.2"};
  a.insert(a.end(), more.begin(), more.end());
  return a;
}

const svc::checkpoint::v1::TrainingRun& run_of(const svc::nn::CheckpointReader& r) {
  REQUIRE(r.message().has_run());
  return r.message().run();
}

// A checkpoint's agent part: all but what svc-agent adds (metadata, the run).
svc::checkpoint::v1::Checkpoint agent_part(const std::string& path) {
  svc::checkpoint::v1::Checkpoint c = svc::nn::CheckpointReader(path).message();
  c.clear_metadata();
  c.clear_run();
  return c;
}

// A learner of these tests and its parameters beyond the defaults.
using Learners = std::vector<std::pair<std::string, std::vector<std::string>>>;

// The learner's name for a section and its files: "a2c", "a2c update_lag=1".
std::string label(const std::string& algo, const std::vector<std::string>& params) {
  return params.empty() ? algo : algo + " " + params.front();
}

}  // namespace

TEST_CASE("train --resume continues a run: steps, updates, episodes and the CSV go on") {
  test::LocalServer server;
  const std::string ckpt = temp_path("resume.ckpt"), csv = temp_path("resume.csv");
  RunOptions o = server.options("a2c");
  o.envs = 4;
  o.seed = 3;
  o.steps = 1000;
  o.save = ckpt;
  o.log = csv;
  o.report_every_s = 0.01;
  std::ostringstream out;
  const Progress first = run_train(o, out);
  // 250 vector steps: 50 a2c updates of 5 steps; every copy finished one 200-step episode.
  REQUIRE(first.steps == 1000);
  REQUIRE(first.updates == 50);
  REQUIRE(first.episodes == 4);
  // A row the run could have written after its last checkpoint, before it was killed.
  std::ofstream(csv, std::ios::app) << "99.000,1200,1.0,60,1.00,5,0,0,0,0,0\n";

  RunOptions r = server.options("a2c");
  r.envs = 4;
  r.seed = 3;
  r.resume = ckpt;
  r.steps = 2000;
  r.log = csv;
  r.report_every_s = 0.01;
  std::ostringstream rout;
  const Progress second = run_train(r, rout);
  CHECK_THAT(rout.str(),
             Catch::Contains("resuming " + ckpt + " at step 1000 (episodes 4, updates 50)"));
  REQUIRE(second.steps == 2000);
  REQUIRE(second.updates == 100);  // counted on from the checkpoint, not from zero
  // The resumed run starts new episodes (the server lost the old ones): one more round.
  REQUIRE(second.episodes == 8);
  REQUIRE(second.seconds >= first.seconds);

  const auto rows = read_log(csv);
  require_continuous(rows);
  REQUIRE(rows.front().steps <= 1000);
  REQUIRE(rows.back().steps == 2000);
  REQUIRE(rows.back().episodes == 8);
  const svc::nn::CheckpointReader saved(ckpt);
  REQUIRE(run_of(saved).steps() == 2000);
  REQUIRE(run_of(saved).target_steps() == 2000);
  REQUIRE(run_of(saved).episodes() == 8);
  fs::remove(ckpt);
  fs::remove(csv);
}

// What --resume guarantees, exactly. The agent comes back bit for bit - weights, optimiser
// state, generators, replay memory or sample pool, counters - and so do the run's counters
// and learning curve; and from there it trains exactly as the agent that saved it would have
// on the same episodes. Not on the old episodes: the server lost those, so a resumed run
// starts new ones, on the maps of continuation_seed(seed, steps) (continuation_seed.h), and
// what was in flight is dropped (an a2c or ppo rollout not yet complete, reinforce's
// unfinished episodes). The agent that was never saved here is given the same: its run
// restarts its episodes at the same step, as a resume does, where nothing is in flight
// (every 200-step episode has just ended, every rollout is complete).
TEST_CASE("train --resume restores the agent exactly and trains on exactly as it would have") {
  test::LocalServer server;
  constexpr std::uint64_t kHalf = 800, kWhole = 1600;  // 200 and 400 steps of 4 copies
  const Learners learners = {{"a2c", {}},
                             {"a2c", {"update_lag=1"}},  // its update in flight when the run ends
                             {"ppo", {"n_steps=25"}},
                             {"reinforce", {"batch_steps=64"}},
                             {"svc-a2c", {"warmup=64", "memory=3000", "batch=32"}}};
  for (const auto& [algo, params] : learners) {
    const std::string name = label(algo, params);
    DYNAMIC_SECTION(name) {
      RunOptions o = server.options(algo);
      o.envs = 4;
      o.seed = 3;
      o.steps = kHalf;
      for (const auto& p : params) o.parameters.set(p);
      o.save = temp_path(name + "_half.ckpt");
      std::ostringstream out;
      run_train(o, out);
      RunOptions r = server.options(algo);  // what svc-agent takes from the checkpoint:
      r.envs = o.envs;                      // the copies and the seed (main.cc)
      r.seed = o.seed;
      r.resume = o.save;
      r.save = temp_path(name + "_resumed.ckpt");
      r.steps = kWhole;
      run_train(r, out);
      INFO(out.str());

      // The same agent, never saved: trained to kHalf, then on to kWhole from new episodes.
      svc::ClientOptions co;
      co.client_name = "resume test";
      ResilientVectorEnv env({server.process.endpoint()}, co, o.config, o.envs, o.seed);
      AgentOptions ao;
      ao.spec = env.spec();
      ao.num_copies = o.envs;
      ao.seed = o.seed;
      ao.parameters = o.parameters;
      auto agent = default_registry().make(algo, ao);
      RunState state;
      TrainOptions t;
      t.seed = o.seed;
      t.steps = kHalf;
      train(*agent, env, t, state);
      auto agent_state = [&] {
        svc::nn::CheckpointWriter w;
        agent->save(w);
        return w.message();
      };
      using google::protobuf::util::MessageDifferencer;
      const auto half = agent_state();
      REQUIRE(MessageDifferencer::Equals(half, agent_part(o.save)));
      t.steps = kWhole;
      train(*agent, env, t, state);
      const auto whole = agent_state();
      REQUIRE_FALSE(MessageDifferencer::Equals(whole, half));  // it went on learning
      REQUIRE(MessageDifferencer::Equals(whole, agent_part(r.save)));

      // The run's counters and learning curve went on from the checkpoint's.
      const svc::nn::CheckpointReader resumed(r.save);
      const RunState saved = run_state_of(resumed);
      REQUIRE(saved.steps == kWhole);
      REQUIRE(resumed.message().run().target_steps() == kWhole);
      REQUIRE(saved.window.total() == state.window.total());
      REQUIRE(saved.window.total() == 8);  // two 200-step episodes of each copy
      REQUIRE(saved.window.recent().size() == state.window.recent().size());
      for (std::size_t i = 0; i < saved.window.recent().size(); ++i) {
        REQUIRE(saved.window.recent()[i].episode_return == state.window.recent()[i].episode_return);
        REQUIRE(saved.window.recent()[i].dirt_cleaned == state.window.recent()[i].dirt_cleaned);
      }
      fs::remove(o.save);
      fs::remove(r.save);
    }
  }
}

TEST_CASE("train --resume keeps the run's environment, changing only the fields given") {
  test::LocalServer server;
  const std::string ckpt = temp_path("env.ckpt");
  const std::string endpoint = server.process.endpoint();
  {
    test::AgentProcess first({"train", "--algo", "a2c", "--connect", endpoint, "--height", "12",
                              "--width", "12", "--max-steps", "50", "--collision", "bump", "--envs",
                              "2", "--steps", "200", "--save", ckpt});
    const auto code = first.wait(60s);
    INFO(first.output());
    REQUIRE(code == 0);
  }
  // Only the episodes' length changes: the map size, the walls' rule and the rest are the run's.
  test::AgentProcess resumed(
      {"train", "--resume", ckpt, "--connect", endpoint, "--max-steps", "60", "--steps", "400"});
  const auto code = resumed.wait(60s);
  INFO(resumed.output());
  REQUIRE(code == 0);
  const RunSettings s = run_settings_of(svc::nn::CheckpointReader(ckpt));
  CHECK(s.config.height() == 12);
  CHECK(s.config.width() == 12);
  CHECK(s.config.max_steps() == 60);
  CHECK(s.config.collision() == svc::v1::COLLISION_BUMP);
  CHECK(s.envs == 2);
  fs::remove(ckpt);
}

TEST_CASE("train --resume: a generator or a map file given replaces the run's map source") {
  test::LocalServer server;
  const std::string ckpt = temp_path("source.ckpt"), map = temp_path("room.txt");
  std::ofstream(map) << "##########\n#R.dddd..#\n#..dBdd..#\n#........#\n"
                     << "#dd....dd#\n#dd....dd#\n#........#\n##########\n";
  const std::string endpoint = server.process.endpoint();
  auto train = [&](std::vector<std::string> args) {
    test::AgentProcess agent(args);
    const auto code = agent.wait(60s);
    INFO(agent.output());
    REQUIRE(code == 0);
    return run_settings_of(svc::nn::CheckpointReader(ckpt)).config;
  };
  svc::v1::EnvConfig c =
      train({"train", "--algo", "a2c", "--connect", endpoint, "--set", "map_file=" + map,
             "--max-steps", "50", "--envs", "2", "--steps", "200", "--save", ckpt});
  REQUIRE(c.generator() == svc::v1::GENERATOR_FILE);
  const std::string bytes = c.map_data();
  REQUIRE_FALSE(bytes.empty());
  // Nothing about the map given: the run's map goes on.
  c = train(
      {"train", "--resume", ckpt, "--connect", endpoint, "--max-steps", "40", "--steps", "400"});
  CHECK(c.generator() == svc::v1::GENERATOR_FILE);
  CHECK(c.map_data() == bytes);
  // Another generator: the file map does not go with it (the server would refuse the pair).
  c = train({"train", "--resume", ckpt, "--connect", endpoint, "--generator", "paper", "--height",
             "12", "--width", "12", "--steps", "600"});
  CHECK(c.generator() == svc::v1::GENERATOR_PAPER);
  CHECK_FALSE(c.has_map_data());
  CHECK(c.height() == 12);
  // And a map file again: the file generator with it, not the run's paper maps.
  c = train({"train", "--resume", ckpt, "--connect", endpoint, "--set", "map_file=" + map,
             "--steps", "800"});
  CHECK(c.generator() == svc::v1::GENERATOR_FILE);
  CHECK(c.map_data() == bytes);
  CHECK(c.max_steps() == 40);  // the fields not given are still the run's
  fs::remove(ckpt);
  fs::remove(map);
}

TEST_CASE("train --resume refuses what it cannot continue, clearly") {
  test::LocalServer server;
  const std::string ckpt = temp_path("no_run.ckpt");
  {
    svc::nn::CheckpointWriter w;  // a checkpoint no training run wrote
    w.set("algorithm", "a2c");
    w.save(ckpt);
  }
  RunOptions r = server.options("a2c");
  r.resume = ckpt;
  std::ostringstream out;
  REQUIRE_THROWS_WITH(run_train(r, out), Catch::Contains("not written by a training run"));
  r.load = ckpt;
  REQUIRE_THROWS_WITH(run_train(r, out), Catch::Contains("exclude each other"));
  r.load.clear();
  r.resume = temp_path("missing.ckpt");
  REQUIRE_THROWS_AS(run_train(r, out), svc::nn::CheckpointError);
  fs::remove(ckpt);
}

// Periodic saves fall where the clock says; what the run learns must not depend on it (a
// save that ran an update early would change which weights act next, or add a mini-batch).
TEST_CASE("train --save-every does not change what a run learns, nor its update count") {
  test::LocalServer server;
  const Learners learners = {
      {"a2c", {}}, {"a2c", {"update_lag=1"}}, {"reinforce", {"batch_steps=64"}}};
  for (const auto& [algo, params] : learners) {
    const std::string name = label(algo, params);
    DYNAMIC_SECTION(name) {
      auto run = [&](double every, const std::string& path) {
        RunOptions o = server.options(algo);
        o.envs = 4;
        o.seed = 3;
        o.steps = 2000;  // 500 vector steps: a2c's 100 rollouts, saves on and off their ends
        for (const auto& p : params) o.parameters.set(p);
        o.save = path;
        o.save_every_s = every;
        std::ostringstream out;
        const Progress p = run_train(o, out);
        auto c = agent_part(path);
        fs::remove(path);
        return std::make_pair(p.updates, c);
      };
      const auto plain = run(0, temp_path(name + "_plain.ckpt"));
      const auto saving = run(0.001, temp_path(name + "_every.ckpt"));
      REQUIRE(saving.first == plain.first);
      REQUIRE(google::protobuf::util::MessageDifferencer::Equals(saving.second, plain.second));
      if (algo == "a2c") REQUIRE(plain.first == 100);  // the last rollout's update counted
    }
  }
}

TEST_CASE("train --save-every leaves a whole checkpoint at every moment, even after SIGKILL") {
  test::LocalServer server;
  const std::string ckpt = temp_path("every.ckpt"), csv = temp_path("every.csv");
  test::AgentProcess agent(
      train_args(server.process.endpoint(), ckpt, {"--save-every", "0.3", "--log", csv}));
  REQUIRE(eventually([&] { return fs::exists(ckpt); }, 60s));
  // Read while it keeps replacing the file: never a partial checkpoint.
  for (int i = 0; i < 25; ++i) {
    INFO(agent.output());
    REQUIRE_NOTHROW(svc::nn::CheckpointReader(ckpt));
    std::this_thread::sleep_for(100ms);
  }
  agent.signal(SIGKILL);
  REQUIRE(agent.wait(10s) == -SIGKILL);
  std::uint64_t at = 0;
  {
    const svc::nn::CheckpointReader r(ckpt);
    at = run_of(r).steps();
    REQUIRE(at > 0);
  }
  // The killed run goes on from there; the CSV rows it wrote after that step are replaced.
  RunOptions o = server.options("a2c");
  o.envs = 4;
  o.resume = ckpt;
  o.steps = at + 400;
  o.log = csv;
  o.report_every_s = 0.01;
  std::ostringstream out;
  REQUIRE(run_train(o, out).steps == at + 400);
  const auto rows = read_log(csv);
  require_continuous(rows);
  REQUIRE(rows.back().steps == at + 400);
  fs::remove(ckpt);
  fs::remove(csv);
}

TEST_CASE("A server killed and restarted under svc-agent train: training goes on") {
  auto server = std::make_unique<ServerProcess>(SVC_SERVER_BINARY,
                                                std::vector<std::string>{"--log-level", "warn"});
  const int port = server->port();
  const std::string ckpt = temp_path("restart.ckpt");
  test::AgentProcess agent(
      train_args(server->endpoint(), ckpt, {"--deadline", "0.5", "--server-wait", "60"}));
  REQUIRE(eventually([&] { return agent.output().find("[a2c] steps") != std::string::npos; }, 60s));
  server->kill();
  std::this_thread::sleep_for(1s);
  server = std::make_unique<ServerProcess>(SVC_SERVER_BINARY,
                                           std::vector<std::string>{"--log-level", "warn"}, port);
  // Back, and learning again: a progress line after the reconnection counts the dropped ones.
  INFO(agent.output());
  REQUIRE(eventually(
      [&] {
        const std::string o = agent.output();
        const auto back = o.find("server back after");
        return back != std::string::npos &&
               o.find("dropped 4 (1 reconnects)", back) != std::string::npos;
      },
      60s));
  CHECK_THAT(agent.output(),
             Catch::Contains("lost the server") && Catch::Contains("4 episodes in flight dropped"));
  agent.signal(SIGINT);
  REQUIRE(agent.wait(30s) == 130);
  const svc::nn::CheckpointReader r(ckpt);
  CHECK(run_of(r).dropped_episodes() == 4);
  CHECK(run_of(r).reconnects() == 1);
  CHECK(run_of(r).steps() > 0);
  fs::remove(ckpt);
}

TEST_CASE("A server that never comes back: svc-agent saves and exits 3 within the bound") {
  test::LocalServer server;
  const std::string ckpt = temp_path("lost.ckpt");
  test::AgentProcess agent(
      train_args(server.process.endpoint(), ckpt, {"--deadline", "0.5", "--server-wait", "2"}));
  REQUIRE(eventually([&] { return agent.output().find("[a2c] steps") != std::string::npos; }, 60s));
  server.process.kill();
  const auto start = std::chrono::steady_clock::now();
  const auto code = agent.wait(60s);
  const double took =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  INFO(agent.output());
  REQUIRE(code == 3);
  // The step's deadline, closing the old handle, the wait and one last attempt (+ slack).
  CHECK(took < 0.5 * 3 + 2 + 4);
  CHECK_THAT(agent.output(),
             Catch::Contains(server.process.endpoint() + " did not come back within 2 s") &&
                 Catch::Contains(": saved " + ckpt));
  const svc::nn::CheckpointReader r(ckpt);
  CHECK(run_of(r).steps() > 0);
  fs::remove(ckpt);
}
