// ResilientVectorEnv against real svc-servers: it steps like RemoteVectorEnv while the server
// is up, rides out a server killed and restarted on the same port (a null step, the dropped
// episodes counted and logged), and gives up with ServerLostError within its bound when the
// server never comes back. Mistakes of the caller are not mistaken for a lost server.
#include "svc/agent/resilient_vector_env.h"

#include <catch2/catch.hpp>
#include <chrono>
#include <future>
#include <memory>
#include <thread>

#include "server_fixture.h"

using namespace svc::agent;
using namespace std::chrono_literals;
using svc::testing::ServerProcess;

namespace {

constexpr int kCopies = 3;

svc::v1::EnvConfig small_world() {
  svc::v1::EnvConfig c;
  c.set_height(12);
  c.set_width(12);
  c.set_max_steps(50);
  c.set_collision(svc::v1::COLLISION_BUMP);
  return c;
}

std::unique_ptr<ServerProcess> start_server(int port = 0) {
  return std::make_unique<ServerProcess>(SVC_SERVER_BINARY,
                                         std::vector<std::string>{"--log-level", "warn"}, port);
}

svc::ClientOptions quick() {
  svc::ClientOptions o;
  o.deadline = 500ms;
  return o;
}

struct Logged {
  std::vector<std::string> lines;
  Recovery recovery(std::chrono::milliseconds wait) {
    Recovery r;
    r.wait = wait;
    r.progress_every = 200ms;
    r.log = [this](const std::string& line) { lines.push_back(line); };
    return r;
  }
  bool has(const std::string& fragment) const {
    for (const auto& l : lines)
      if (l.find(fragment) != std::string::npos) return true;
    return false;
  }
};

// A server and a resilient environment of kCopies on it, reset, its log kept.
struct Running {
  std::unique_ptr<ServerProcess> server = start_server();
  Logged log;
  ResilientVectorEnv env;
  std::vector<std::uint8_t> actions = std::vector<std::uint8_t>(kCopies, 1);
  explicit Running(std::chrono::milliseconds wait)
      : env({server->endpoint()}, quick(), small_world(), kCopies, 7, log.recovery(wait)) {
    env.reset(7);
  }
};

}  // namespace

TEST_CASE("While the server is up it steps exactly like a RemoteVectorEnv") {
  auto server = start_server();
  ResilientVectorEnv resilient({server->endpoint()}, quick(), small_world(), kCopies, 7);
  svc::Client client(server->endpoint());
  svc::RemoteVectorEnv plain(client, small_world(), kCopies, 7, svc::v1::AUTORESET_MODE_SAME_STEP);
  REQUIRE(resilient.reset(7).observations == plain.reset(7).observations);
  std::vector<std::uint8_t> actions(kCopies);
  for (int t = 0; t < 120; ++t) {  // over two episodes of 50 steps
    for (int i = 0; i < kCopies; ++i) actions[i] = static_cast<std::uint8_t>((t * 7 + i) % 4);
    const svc::Batch& a = resilient.step(actions);
    const svc::Batch& b = plain.step(actions);
    REQUIRE_FALSE(resilient.dropped());
    REQUIRE(a.observations == b.observations);
    REQUIRE(a.rewards == b.rewards);
    REQUIRE(a.final_copies == b.final_copies);
  }
  REQUIRE(resilient.dropped_episodes() == 0);
  REQUIRE(resilient.reconnects() == 0);
}

TEST_CASE("A server killed and restarted costs the episodes in flight, counted, and no more") {
  Running r(30s);
  auto& server = r.server;
  auto& log = r.log;
  auto& env = r.env;
  auto& actions = r.actions;
  const int port = server->port();
  std::vector<std::uint8_t> seen;
  for (int t = 0; t < 10; ++t) seen = env.step(actions).observations;

  server->kill();
  // The step waits in another thread while this one restarts the server (a child dies with
  // the thread that started it, PR_SET_PDEATHSIG, so the server must be started from here).
  auto stepped =
      std::async(std::launch::async, [&]() -> const svc::Batch& { return env.step(actions); });
  std::this_thread::sleep_for(1500ms);
  server = start_server(port);
  const svc::Batch& b = stepped.get();
  // The null step: every cut episode ends truncated where the agent last saw it.
  REQUIRE(env.dropped());
  REQUIRE(env.dropped_episodes() == kCopies);
  REQUIRE(env.reconnects() == 1);
  REQUIRE(b.final_copies == std::vector<int>{0, 1, 2});
  REQUIRE(b.final_observations == seen);
  REQUIRE(b.truncated == std::vector<std::uint8_t>(kCopies, 1));
  REQUIRE(b.terminated == std::vector<std::uint8_t>(kCopies, 0));
  REQUIRE(b.rewards == std::vector<float>(kCopies, 0.0f));
  REQUIRE(b.observations.size() == seen.size());
  for (const auto& info : b.infos) REQUIRE(info.steps == 0);  // new episodes
  CHECK(log.has("lost the server"));
  CHECK(log.has("server back after"));
  CHECK(log.has("3 episodes in flight dropped"));

  // And it goes on as usual on the new server.
  for (int t = 0; t < 60; ++t) {
    env.step(actions);
    REQUIRE_FALSE(env.dropped());
  }
  REQUIRE(env.dropped_episodes() == kCopies);
}

TEST_CASE("A server that never comes back is a ServerLostError within the bound") {
  Running r(1500ms);
  auto& server = r.server;
  auto& log = r.log;
  auto& env = r.env;
  auto& actions = r.actions;
  env.step(actions);
  server->kill();
  const auto start = std::chrono::steady_clock::now();
  std::string message;
  try {
    env.step(actions);
    FAIL("no error for a server that is gone");
  } catch (const ServerLostError& e) {
    message = e.what();
  }
  const double took =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  // The step's deadline, closing the old handle (one more), the wait, the last attempt.
  CHECK(took >= 1.5);
  CHECK(took < 0.5 * 3 + 1.5 + 3.0);
  CHECK_THAT(message, Catch::Contains(server->endpoint()) &&
                          Catch::Contains("did not come back within 1.5 s"));
  CHECK(log.has("still waiting for"));
  // Lost for good: later calls say so instead of touching a closed handle.
  REQUIRE_THROWS_AS(env.step(actions), ServerLostError);
}

TEST_CASE("Waiting switched off: a lost server is an error after one deadline") {
  Running r(0ms);
  r.server->kill();
  REQUIRE_THROWS_WITH(r.env.step(r.actions), Catch::Contains("not waiting"));
}

TEST_CASE("The caller's mistakes are errors, not a lost server") {
  Running r(30s);
  std::vector<std::uint8_t> too_few(kCopies - 1, 0), bad(kCopies, 9);
  REQUIRE_THROWS_AS(r.env.step(too_few), std::invalid_argument);
  REQUIRE_THROWS_AS(r.env.step(bad), svc::ServerError);
  REQUIRE(r.env.reconnects() == 0);
  REQUIRE(r.log.lines.empty());
  REQUIRE_NOTHROW(r.env.step(r.actions));
}
