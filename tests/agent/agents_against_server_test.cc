// Every registered agent trains briefly and evaluates a few episodes against a real server;
// checkpoints round-trip through svc-agent's code and a mismatched one is refused.
#include <fcntl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <atomic>
#include <catch2/catch.hpp>
#include <chrono>
#include <csignal>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <sstream>
#include <thread>

#include "server_fixture.h"
#include "summary.h"
#include "svc/agent/random_agent.h"
#include "svc/agent/trainer.h"
#include "svc/nn/checkpoint.h"

using namespace svc::agent;
namespace fs = std::filesystem;

namespace {

// The compass agent needs the memory observation with its compass; the others take the
// fixture's default observation.
void observation_for(const std::string& algo, RunOptions& o) {
  if (algo != "compass") return;
  o.config.set_observation(svc::v1::OBSERVATION_MODE_MEMORY);
  o.config.set_memory_compass(1);
}

// The paper's full task (docs/world.md) on 16 x 16 maps (walls end an episode, 20000 steps), with
// the compass.
RunOptions small_full_task(const test::LocalServer& server, const std::string& algo) {
  RunOptions o = server.options(algo);
  observation_for("compass", o);
  o.config.set_height(16);
  o.config.set_width(16);
  o.config.set_max_steps(20000);
  o.config.set_collision(svc::v1::COLLISION_TERMINATE);
  o.episodes = 8;
  o.envs = 4;
  o.seed = 600;
  return o;
}

std::string temp_path(const std::string& name) {
  return (fs::temp_directory_path() / ("svc_agent_test_" + std::to_string(::getpid()) + "_" + name))
      .string();
}

}  // namespace

TEST_CASE("Every agent trains and evaluates against a real server") {
  test::LocalServer server;
  for (const auto& algo : default_registry().names()) {
    DYNAMIC_SECTION(algo) {
      RunOptions o = server.options(algo);
      o.envs = 4;
      o.steps = 600;
      o.seed = 3;
      o.save = temp_path(algo + ".ckpt");
      o.log = temp_path(algo + ".csv");
      if (algo == "svc-a2c") o.parameters.set("warmup=64");
      observation_for(algo, o);
      std::ostringstream out;
      const Progress p = run_train(o, out);
      REQUIRE(p.steps >= 600);
      REQUIRE(fs::exists(o.save));
      std::ifstream log(o.log);
      std::string header;
      std::getline(log, header);
      REQUIRE(header.find("steps_per_s") != std::string::npos);

      RunOptions e = server.options(algo);
      observation_for(algo, e);
      e.load = o.save;
      e.episodes = 5;
      e.envs = 2;
      e.seed = 500;
      e.csv = temp_path(algo + "_eval.csv");
      std::ostringstream eout;
      const auto results = run_eval(e, eout);
      REQUIRE(results.size() == 5);
      for (std::size_t i = 0; i < results.size(); ++i) {
        REQUIRE(results[i].seed == 500 + i);
        REQUIRE(results[i].info.steps >= 1);
        REQUIRE(results[i].info.steps <= 200);
      }
      REQUIRE(eout.str().find("dirt_cleaned") != std::string::npos);
      std::ifstream csv(e.csv);
      std::string line;
      std::getline(csv, line);
      REQUIRE(line ==
              "agent,seed,cleaned,dirt_left,initial_dirt,steps,dirt_cleaned,efficiency,"
              "wasted_moves,heavy_entries,collisions,coverage,return");
      int rows = 0;
      while (std::getline(csv, line)) ++rows;
      REQUIRE(rows == 5);
      fs::remove(o.save);
      fs::remove(o.log);
      fs::remove(e.csv);
    }
  }
}

TEST_CASE(
    "Every learner trains and acts on the memory observation, one level or four, with or "
    "without the compass") {
  test::LocalServer server;
  for (const std::string algo : {"a2c", "ppo", "reinforce", "svc-a2c"}) {
    for (const int levels : {1, 4}) {
      for (const int compass : {0, 1}) {
        DYNAMIC_SECTION(algo << " levels " << levels << " compass " << compass) {
          RunOptions o = server.options(algo);
          o.config.set_observation(svc::v1::OBSERVATION_MODE_MEMORY);
          o.config.set_memory_levels(levels);
          o.config.set_memory_compass(compass);
          o.config.set_collision(svc::v1::COLLISION_TERMINATE);
          o.parameters.set("with_stop=1");
          if (algo == "svc-a2c") o.parameters.set("warmup=64");
          o.envs = 2;
          o.steps = 300;
          o.save = temp_path(algo + "_memory.ckpt");
          std::ostringstream out;
          REQUIRE(run_train(o, out).steps >= 300);
          RunOptions e = o;
          e.load = o.save;
          e.episodes = 2;
          const auto results = run_eval(e, out);
          REQUIRE(results.size() == 2);
          fs::remove(o.save);
        }
      }
    }
  }
}

TEST_CASE("a2c with dirt_presence keeps it in its checkpoint: eval builds the same network") {
  test::LocalServer server;
  RunOptions o = server.options("a2c");
  o.config.set_observation(svc::v1::OBSERVATION_MODE_MEMORY);
  o.config.set_memory_levels(4);
  o.config.set_collision(svc::v1::COLLISION_TERMINATE);
  o.parameters.set("with_stop=1");
  o.parameters.set("dirt_presence=1");
  o.envs = 2;
  o.steps = 200;
  o.save = temp_path("a2c_presence.ckpt");
  std::ostringstream out;
  REQUIRE(run_train(o, out).steps >= 200);
  RunOptions e = o;
  e.parameters = {};  // from the checkpoint alone
  e.load = o.save;
  e.episodes = 2;
  CHECK(run_eval(e, out).size() == 2);
  fs::remove(o.save);
}

TEST_CASE(
    "compass cleans a map to the end and STOPs, and without its compass it is a clear error") {
  test::LocalServer server;
  const RunOptions e = small_full_task(server, "compass");
  std::ostringstream out;
  for (const EpisodeResult& r : run_eval(e, out)) {
    INFO("seed " << r.seed);
    CHECK(r.info.collisions == 0);
    CHECK(r.info.steps < 20000);  // ended by its STOP
    CHECK(!r.truncated);
    CHECK(r.info.dirt_cleaned > 0.9);
    // It STOPs when its last observation's summaries say nothing is left.
    CHECK(r.known_dirt_end == 0);
    CHECK(r.frontier_end == 0);
  }
  CHECK_THAT(out.str(), Catch::Contains("at the step limit: 0 of 8 episodes"));
  RunOptions plain = server.options("compass");
  plain.episodes = 1;
  CHECK_THROWS_WITH(run_eval(plain, out), Catch::Contains("memory_compass=1"));
}

TEST_CASE("eval says what the robot knew was left in episodes that ran out of steps") {
  test::LocalServer server;
  RunOptions e = server.options("random");
  e.config.set_observation(svc::v1::OBSERVATION_MODE_MEMORY);
  e.config.set_height(16);
  e.config.set_width(16);
  e.config.set_collision(svc::v1::COLLISION_BUMP);  // only the step limit ends an episode
  e.config.set_max_steps(30);
  e.episodes = 4;
  e.envs = 4;
  std::ostringstream out;
  for (const EpisodeResult& r : run_eval(e, out)) {
    CHECK(r.truncated);
    // 30 random steps see dirt they do not clean and leave most of a 16 x 16 map unseen.
    CHECK(r.known_dirt_end > 0);
    CHECK(r.frontier_end > 0);
  }
  CHECK_THAT(out.str(), Catch::Contains("at the step limit: 4 of 4 episodes; of them 0 with "
                                        "nothing left to explore (frontier 0), 4 with known "
                                        "reachable dirt left"));

  // With the window alone there are no summaries to read.
  RunOptions plain = server.options("random");
  plain.episodes = 2;
  std::ostringstream plain_out;
  for (const EpisodeResult& r : run_eval(plain, plain_out)) CHECK(r.known_dirt_end == -1);
  CHECK_THAT(plain_out.str(), !Catch::Contains("at the step limit"));
}

// Residual policy learning: an untrained a2c starts near the compass agent it is a residual
// over (its policy head starts near uniform, so the prior decides), and without the
// compass the parameter is a clear error.
TEST_CASE("a2c's compass_prior starts it where the compass agent is") {
  test::LocalServer server;
  RunOptions e = small_full_task(server, "a2c");
  e.parameters.set("with_stop=1");
  e.parameters.set("compass_prior=6");
  std::ostringstream out;
  const auto results = run_eval(e, out);
  CHECK(mean_metric(results, "dirt_cleaned") > 0.8);
  for (const EpisodeResult& r : results) CHECK(r.info.collisions == 0);
  e.parameters.set("compass_prior=0");
  CHECK(mean_metric(run_eval(e, out), "dirt_cleaned") < 0.5);  // untrained, no prior

  RunOptions plain = server.options("a2c");
  plain.parameters.set("compass_prior=3");
  plain.episodes = 1;
  CHECK_THROWS_WITH(run_eval(plain, out), Catch::Contains("memory_compass=1"));
}

TEST_CASE("Evaluation is reproducible: same seed, same episodes") {
  test::LocalServer server;
  RunOptions e = server.options("random");
  e.episodes = 6;
  e.envs = 3;
  e.seed = 77;
  std::ostringstream out;
  const auto a = run_eval(e, out);
  const auto b = run_eval(e, out);
  for (std::size_t i = 0; i < a.size(); ++i) {
    REQUIRE(a[i].info.initial_dirt == b[i].info.initial_dirt);
    REQUIRE(a[i].info.cleaned == b[i].info.cleaned);
  }
}

TEST_CASE("eval --temperature samples a learner's policy flatter, and says so") {
  test::LocalServer server;
  RunOptions e = server.options("a2c");  // untrained: its first weights, the same each run
  e.episodes = 4;
  e.envs = 2;
  e.seed = 91;
  std::ostringstream plain_out, one_out, hot_out;
  const auto plain = run_eval(e, plain_out);
  e.choice.temperature = 1.0;
  const auto one = run_eval(e, one_out);
  e.choice.temperature = 8.0;
  const auto hot = run_eval(e, hot_out);
  REQUIRE(plain.size() == hot.size());
  bool differs = false;
  for (std::size_t i = 0; i < plain.size(); ++i) {
    CHECK(one[i].info.cleaned == plain[i].info.cleaned);  // T = 1 is the policy as trained
    CHECK(one[i].info.steps == plain[i].info.steps);
    differs = differs || hot[i].info.cleaned != plain[i].info.cleaned;
  }
  CHECK(differs);
  CHECK_THAT(plain_out.str(), Catch::Contains("actions: sampled\n"));
  CHECK_THAT(hot_out.str(), Catch::Contains("actions: sampled at temperature 8"));
}

TEST_CASE("eval --record films the evaluated episode for every agent") {
  test::LocalServer server;
  for (const auto& algo : default_registry().names()) {
    DYNAMIC_SECTION(algo) {
      RunOptions e = server.options(algo);
      observation_for(algo, e);
      e.episodes = 1;
      e.seed = 500;
      e.record = temp_path(algo + ".gif");
      std::ostringstream out;
      const auto results = run_eval(e, out);
      REQUIRE(results.size() == 1);
      // One frame before the first step and one after every step: the whole episode.
      const std::string expected = "recorded " + std::to_string(results[0].info.steps + 1) +
                                   " frames of the episode of "
                                   "seed 500";
      CHECK_THAT(out.str(), Catch::Contains(expected));
      std::ifstream gif(e.record, std::ios::binary);
      std::string magic(6, '\0');
      gif.read(magic.data(), 6);
      CHECK(magic == "GIF89a");
      CHECK(fs::file_size(e.record) > 1000);
      fs::remove(e.record);
    }
  }
}

TEST_CASE("eval refuses a checkpoint of another algorithm or a corrupt one") {
  test::LocalServer server;
  RunOptions o = server.options("a2c");
  o.envs = 2;
  o.steps = 20;
  o.save = temp_path("mismatch.ckpt");
  std::ostringstream out;
  run_train(o, out);

  RunOptions e = server.options("reinforce");
  e.load = o.save;
  e.episodes = 1;
  REQUIRE_THROWS_WITH(run_eval(e, out), Catch::Contains("algorithm 'a2c', not 'reinforce'"));

  RunOptions bigger = server.options("a2c");
  bigger.load = o.save;
  bigger.episodes = 1;
  bigger.parameters.set("hidden1=32");
  REQUIRE_THROWS_AS(run_eval(bigger, out), svc::nn::CheckpointError);

  {
    std::fstream f(o.save, std::ios::in | std::ios::out | std::ios::binary);
    f.seekp(100);
    f.put('\x7f');
  }
  RunOptions corrupt = server.options("a2c");
  corrupt.load = o.save;
  corrupt.episodes = 1;
  REQUIRE_THROWS_WITH(run_eval(corrupt, out), Catch::Contains("checksum"));
  fs::remove(o.save);
}

TEST_CASE("train and eval check their output paths before the work, and svc-a2c its memory") {
  test::LocalServer server;
  const std::string nowhere = temp_path("no_such_dir") + "/out";
  std::ostringstream out;
  RunOptions t = server.options("a2c");
  t.envs = 2;
  t.steps = 1'000'000'000;  // it would train for hours: the error must come first
  t.save = nowhere + ".ckpt";
  REQUIRE_THROWS_WITH(run_train(t, out), Catch::Contains("--save " + t.save + ": no directory"));
  t.save.clear();
  t.log = fs::temp_directory_path().string();
  REQUIRE_THROWS_WITH(run_train(t, out), Catch::Contains("is a directory"));
  t.log.clear();
  t.report_every_s = 0;
  REQUIRE_THROWS_WITH(run_train(t, out), Catch::Contains("--progress-every must be positive"));

  RunOptions e = server.options("random");
  e.episodes = 1;
  e.csv = nowhere + ".csv";
  std::ostringstream eval_out;
  REQUIRE_THROWS_WITH(run_eval(e, eval_out), Catch::Contains("--csv " + e.csv + ": no directory"));
  e.csv.clear();
  e.record = nowhere + ".gif";
  REQUIRE_THROWS_WITH(run_eval(e, eval_out), Catch::Contains("--record " + e.record));
  CHECK(eval_out.str().empty());  // no summary: nothing was evaluated before the error

  // A replay memory smaller than what its first update waits for would never learn.
  RunOptions small = server.options("svc-a2c");
  small.steps = 100;
  small.parameters.set("memory=1000");
  REQUIRE_THROWS_WITH(run_train(small, out),
                      Catch::Contains("memory 1000 is smaller than the 2000 samples"));
  RunOptions narrow = server.options("a2c");
  narrow.steps = 100;
  narrow.parameters.set("hidden1=0");
  REQUIRE_THROWS_WITH(run_train(narrow, out), Catch::Contains("hidden1: 0 is not between"));
}

TEST_CASE("a run stopped before its first step leaves the --save file as it was") {
  test::LocalServer server;
  const std::string ckpt = temp_path("kept.ckpt");
  std::ostringstream out;
  RunOptions first = server.options("a2c");
  first.envs = 2;
  first.steps = 200;
  first.save = ckpt;
  run_train(first, out);
  const auto before = fs::last_write_time(ckpt);
  const std::string bytes = [&] {
    std::ifstream in(ckpt, std::ios::binary);
    return std::string(std::istreambuf_iterator<char>(in), {});
  }();

  // Another run, untrained, told to save there and interrupted before it took a step.
  RunOptions second = server.options("a2c");
  second.envs = 2;
  second.seed = 99;
  second.steps = 200;
  second.save = ckpt;
  const std::atomic<bool> stop{true};
  std::ostringstream second_out;
  REQUIRE(run_train(second, second_out, &stop).steps == 0);
  CHECK_THAT(second_out.str(), Catch::Contains("left as it was"));
  std::ifstream in(ckpt, std::ios::binary);
  CHECK(std::string(std::istreambuf_iterator<char>(in), {}) == bytes);
  CHECK(fs::last_write_time(ckpt) == before);
  fs::remove(ckpt);
}

TEST_CASE("a learner that fails in its update does not overwrite the --save file") {
  // A learner whose fifth update throws halfway, as an allocation failing mid-backward would.
  class FailsInLearn : public RandomAgent {
   public:
    using RandomAgent::RandomAgent;
    bool learns() const override { return true; }
    void learn() override {
      if (++calls_ == 5) throw std::runtime_error("out of memory halfway through an update");
    }

   private:
    int calls_ = 0;
  };
  struct Registered {
    Registered() {
      default_registry().add("test-fails-in-learn", "fails in its fifth learn()",
                             [](AgentOptions& o) { return std::make_unique<FailsInLearn>(o); });
    }
    ~Registered() { default_registry().remove("test-fails-in-learn"); }
  } registered;

  test::LocalServer server;
  const std::string ckpt = temp_path("good.ckpt");
  { std::ofstream(ckpt, std::ios::binary) << "an earlier run's checkpoint"; }
  RunOptions o = server.options("test-fails-in-learn");
  o.envs = 2;
  o.steps = 200;
  o.save = ckpt;
  std::ostringstream out;
  REQUIRE_THROWS_AS(run_train(o, out), LearnerFailure);
  CHECK_THAT(out.str(), Catch::Contains("the learner failed at step 8: out of memory"));
  CHECK_THAT(out.str(), Catch::Contains(ckpt + " left as it was"));
  std::ifstream in(ckpt, std::ios::binary);
  CHECK(std::string(std::istreambuf_iterator<char>(in), {}) == "an earlier run's checkpoint");
  fs::remove(ckpt);
}

TEST_CASE("svc-agent saves a checkpoint when interrupted by SIGINT") {
  test::LocalServer server;
  const std::string ckpt = temp_path("sigint.ckpt");
  int out[2];
  REQUIRE(::pipe(out) == 0);
  const pid_t pid = ::fork();
  REQUIRE(pid >= 0);
  if (pid == 0) {
    ::dup2(out[1], 1);
    ::close(out[0]);
    ::execl(SVC_AGENT_BINARY, SVC_AGENT_BINARY, "train", "--algo", "a2c", "--connect",
            server.process.endpoint().c_str(), "--height", "12", "--width", "12", "--steps",
            "100000000", "--envs", "2", "--save", ckpt.c_str(), "--progress-every", "0.2",
            static_cast<char*>(nullptr));
    ::_exit(127);
  }
  ::close(out[1]);
  // Interrupt once it is training (its first progress line), not while it is still starting:
  // on a loaded machine a fixed wait could send SIGINT before main() has taken the signal.
  char c = 0;
  while (::read(out[0], &c, 1) == 1 && c != '\n') {
  }
  REQUIRE(c == '\n');
  ::kill(pid, SIGINT);
  // Keep reading (a full pipe would stall it) until it exits.
  std::thread drain([fd = out[0]] {
    char buf[4096];
    while (::read(fd, buf, sizeof buf) > 0) {
    }
  });
  int status = 0;
  for (int i = 0; i < 200 && ::waitpid(pid, &status, WNOHANG) == 0; ++i)
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
  const bool stopped = ::waitpid(pid, &status, WNOHANG) != 0;
  if (!stopped) {
    ::kill(pid, SIGKILL);
    ::waitpid(pid, &status, 0);
  }
  drain.join();  // the pipe's writer is gone either way
  ::close(out[0]);
  if (!stopped) FAIL("svc-agent did not stop within 20 s of SIGINT");
  REQUIRE(WIFEXITED(status));
  REQUIRE(WEXITSTATUS(status) == 130);
  REQUIRE_NOTHROW(svc::nn::CheckpointReader(ckpt));
  REQUIRE(svc::nn::CheckpointReader(ckpt).get("algorithm") == "a2c");
  fs::remove(ckpt);
}

TEST_CASE("A learner walled in on all four sides stops instead of bumping") {
  test::LocalServer server;
  // The robot's cell is open on no side; dirt lies beyond the walls, out of reach.
  const std::string map =
      "########\n"
      "#dd#dd.#\n"
      "#dd###.#\n"
      "####R#.#\n"
      "#dd###.#\n"
      "#d.....#\n"
      "#......#\n"
      "########\n";
  for (const std::string algo : {"a2c", "ppo", "reinforce", "svc-a2c"}) {
    DYNAMIC_SECTION(algo) {
      RunOptions e = server.options(algo);
      e.config.set_map_data(map);
      e.episodes = 3;
      e.envs = 1;
      std::ostringstream out;
      const auto results = run_eval(e, out);
      for (const auto& r : results) {
        REQUIRE(r.info.steps == 1);
        REQUIRE(r.info.collisions == 0);
      }
    }
  }
}

TEST_CASE(
    "a2c, ppo and reinforce never walk into a wall they see: their moves into walls are masked") {
  test::LocalServer server;
  const std::string algo = GENERATE("a2c", "ppo", "reinforce");
  CAPTURE(algo);
  auto collisions = [&](const std::string& mask) {
    RunOptions e = server.options(algo);  // untrained: a near-uniform policy, as a random walk
    e.parameters.set("mask_walls=" + mask);
    e.episodes = 8;
    e.envs = 4;
    e.seed = 77;
    std::ostringstream out;
    std::uint64_t total = 0;
    for (const auto& r : run_eval(e, out)) total += r.info.collisions;
    return total;
  };
  REQUIRE(collisions("1") == 0);
  // The same policy unmasked bumps into the walls of these 12 x 12 maps many times.
  REQUIRE(collisions("0") > 20);
}
