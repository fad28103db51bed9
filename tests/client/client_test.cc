// svc::Client against a real svc-server process on a free loopback port.
#include "svc/client/client.h"

#include <signal.h>

#include <catch2/catch.hpp>
#include <chrono>
#include <string>
#include <thread>
#include <vector>

#include "bytes.h"
#include "server_process.h"
#include "svc/sim/vector_env.h"

namespace {

namespace v1 = svc::v1;
using svc::testing::bytes;
using svc::testing::ServerProcess;
using namespace std::chrono_literals;

v1::EnvConfig small_config() {
  v1::EnvConfig c;
  c.set_height(14);
  c.set_width(13);
  c.set_max_steps(40);
  return c;
}

svc::sim::Config small_sim_config() {
  svc::sim::Config c;
  c.height = 14;
  c.width = 13;
  c.max_steps = 40;
  return c;
}

// Runs `call` and returns the code of the ServerError it must throw.
template <typename F>
v1::Error::Code server_error_of(F&& call) {
  try {
    call();
  } catch (const svc::ServerError& e) {
    INFO(e.what());
    CHECK_FALSE(std::string(e.what()).empty());
    return e.code();
  }
  FAIL("no ServerError was thrown");
  return v1::Error::OK;
}

std::vector<std::uint8_t> random_actions(int n, std::uint32_t& state, int choices = 4) {
  std::vector<std::uint8_t> a(n);
  for (auto& x : a)
    x = static_cast<std::uint8_t>(((state = state * 1664525u + 1013904223u) >> 16) % choices);
  return a;
}

}  // namespace

TEST_CASE("hello reports protocol v1, the server's release and limits") {
  ServerProcess server(SVC_SERVER_BINARY);
  svc::Client client(server.endpoint());
  const v1::HelloResponse& hello = client.hello();
  CHECK(hello.protocol_version() == 1);
  CHECK_FALSE(hello.server_version().empty());
  CHECK(hello.limits().max_copies_per_handle() > 0);
  CHECK(hello.limits().idle_timeout_s() == 600);
  CHECK(client.ping() > 0ns);
}

TEST_CASE("a hello of another protocol version is refused naming both versions") {
  ServerProcess server(SVC_SERVER_BINARY);
  svc::Client client(server.endpoint());
  v1::Request request;
  request.mutable_hello()->set_protocol_version(7);
  const v1::Response response = client.call(request);
  REQUIRE(response.has_error());
  CHECK(response.error().code() == v1::Error::FAILED_PRECONDITION);
  CHECK_THAT(response.error().message(), Catch::Contains("7") && Catch::Contains("1"));
  CHECK(client.hello().protocol_version() == 1);
}

TEST_CASE("make, reset, step, render and close over the wire") {
  ServerProcess server(SVC_SERVER_BINARY);
  svc::Client client(server.endpoint());
  const svc::Made made = client.make(small_config(), 2, 9);
  CHECK(made.handle != 0);
  CHECK(made.spec.num_copies() == 2);
  CHECK(made.spec.config().height() == 14);
  const svc::Batch reset = client.reset(made.handle);
  CHECK(reset.num_copies == 2);
  CHECK(reset.observation_size == 4 * 11 * 11);
  CHECK(reset.observations.size() == 2 * reset.observation_size);
  CHECK(reset.rewards == std::vector<float>{0, 0});
  CHECK(reset.infos[0].steps == 0);
  CHECK(reset.infos[0].initial_dirt > 0);
  const std::vector<std::uint8_t> actions = {2, 3};
  const svc::Batch step = client.step(made.handle, actions);
  CHECK(step.infos[0].steps == 1);
  CHECK(step.infos[1].steps == 1);
  const svc::Rendered png = client.render(made.handle, 1);
  CHECK(png.format == v1::RENDER_FORMAT_PNG);
  CHECK(png.data.substr(1, 3) == "PNG");
  const svc::Rendered rgb = client.render(made.handle, 0, v1::RENDER_FORMAT_RGB);
  CHECK(rgb.data.size() == std::size_t(rgb.height) * rgb.width * 3);
  CHECK(rgb.height == 14 * 8);
  client.close(made.handle);
  CHECK(server_error_of([&] { client.step(made.handle, actions); }) == v1::Error::NOT_FOUND);
}

TEST_CASE("the same seed gives the same bytes over the wire as an in-process VectorEnv") {
  ServerProcess server(SVC_SERVER_BINARY);
  svc::Client client(server.endpoint());
  const int copies = GENERATE(1, 7, 130);
  const auto mode = GENERATE(v1::AUTORESET_MODE_NEXT_STEP, v1::AUTORESET_MODE_SAME_STEP);
  const svc::Made made = client.make(small_config(), copies, 1234, mode);
  svc::sim::VectorEnv local(small_sim_config(), copies, 1234,
                            mode == v1::AUTORESET_MODE_SAME_STEP ? svc::sim::Autoreset::kSameStep
                                                                 : svc::sim::Autoreset::kNextStep);
  local.reset();
  const svc::Batch first = client.reset(made.handle);
  REQUIRE(bytes(first.observations) == bytes(local.observations()));
  std::uint32_t state = 99;
  for (int t = 0; t < 120; ++t) {
    const auto actions = random_actions(copies, state, 5);
    local.step(actions);
    const svc::Batch b = client.step(made.handle, actions);
    REQUIRE(bytes(b.observations) == bytes(local.observations()));
    for (int i = 0; i < copies; ++i) {
      REQUIRE(b.rewards[i] == local.rewards()[i]);
      REQUIRE(b.terminated[i] == local.terminated()[i]);
      REQUIRE(b.truncated[i] == local.truncated()[i]);
      const auto& s = local.infos()[i];
      REQUIRE(b.infos[i].cleaned == s.cleaned);
      REQUIRE(b.infos[i].dirt_left == s.dirt_left);
      REQUIRE(b.infos[i].steps == s.steps);
      REQUIRE(b.infos[i].wasted_moves == s.wasted_moves);
      REQUIRE(b.infos[i].efficiency == s.efficiency());
      REQUIRE(b.infos[i].episode_return == s.episode_return);
    }
    std::vector<int> finals = local.final_copies();
    REQUIRE(b.final_copies == finals);
    for (std::size_t j = 0; j < finals.size(); ++j) {
      REQUIRE(bytes({b.final_observations.data() + j * b.observation_size, b.observation_size}) ==
              bytes(local.final_observation(finals[j])));
      REQUIRE(b.final_infos[j].steps == local.final_info(finals[j]).steps);
    }
  }
}

TEST_CASE("next-step autoreset: the step after the end starts a new episode, reward 0") {
  ServerProcess server(SVC_SERVER_BINARY);
  svc::Client client(server.endpoint());
  const auto h = client.make(small_config(), 2, 5, v1::AUTORESET_MODE_NEXT_STEP).handle;
  client.reset(h);
  const std::vector<std::uint8_t> stop_first = {4, 0};
  const svc::Batch ended = client.step(h, stop_first);
  CHECK(ended.terminated[0]);
  CHECK(ended.infos[0].steps == 1);
  const svc::Batch next = client.step(h, stop_first);  // copy 0's STOP is ignored
  CHECK_FALSE(next.terminated[0]);
  CHECK(next.rewards[0] == 0.0f);
  CHECK(next.infos[0].steps == 0);
  CHECK(next.infos[1].steps == 2);
  CHECK(next.final_copies.empty());
}

TEST_CASE("same-step autoreset: the ending step returns the new episode and the final one") {
  ServerProcess server(SVC_SERVER_BINARY);
  svc::Client client(server.endpoint());
  const auto h = client.make(small_config(), 3, 5, v1::AUTORESET_MODE_SAME_STEP).handle;
  client.reset(h);
  const std::vector<std::uint8_t> actions = {0, 4, 0};
  const svc::Batch b = client.step(h, actions);
  CHECK(b.terminated[1]);
  CHECK(b.infos[1].steps == 0);
  REQUIRE(b.final_copies == std::vector<int>{1});
  CHECK(b.final_infos[0].steps == 1);
  CHECK(b.final_observations.size() == b.observation_size);
}

TEST_CASE("disabled autoreset: an ended copy is FAILED_PRECONDITION until it is reset") {
  ServerProcess server(SVC_SERVER_BINARY);
  svc::Client client(server.endpoint());
  const auto h = client.make(small_config(), 2, 5, v1::AUTORESET_MODE_DISABLED).handle;
  client.reset(h);
  const std::vector<std::uint8_t> stop_second = {0, 4};
  CHECK(client.step(h, stop_second).terminated[1]);
  const std::vector<std::uint8_t> up = {0, 0};
  CHECK(server_error_of([&] { client.step(h, up); }) == v1::Error::FAILED_PRECONDITION);
  const std::vector<int> second = {1};
  const svc::Batch reset = client.reset(h, std::nullopt, second);
  CHECK(reset.infos[0].steps == 1);
  CHECK(reset.infos[1].steps == 0);
  CHECK(client.step(h, up).infos[1].steps == 1);
}

TEST_CASE("every bad input gets its error code, and the next good request is served") {
  ServerProcess server(SVC_SERVER_BINARY, {"--max-copies-per-handle", "16"});
  svc::Client client(server.endpoint());
  const auto h = client.make(small_config(), 2, 1, v1::AUTORESET_MODE_DISABLED).handle;
  client.reset(h);
  const std::vector<std::uint8_t> good = {0, 1};
  struct Case {
    const char* what;
    v1::Error::Code code;
    std::function<void()> call;
  };
  const std::vector<Case> cases = {
      {"unknown handle", v1::Error::NOT_FOUND, [&] { client.step(h ^ 0xfff, good); }},
      {"too few actions", v1::Error::INVALID_ARGUMENT,
       [&] { client.step(h, std::vector<std::uint8_t>{0}); }},
      {"too many actions", v1::Error::INVALID_ARGUMENT,
       [&] {
         client.step(h, std::vector<std::uint8_t>{0, 0, 0});
       }},
      {"action out of range", v1::Error::INVALID_ARGUMENT,
       [&] {
         client.step(h, std::vector<std::uint8_t>{0, 5});
       }},
      {"bad height", v1::Error::INVALID_ARGUMENT,
       [&] {
         v1::EnvConfig c = small_config();
         c.set_height(2);
         client.make(c);
       }},
      {"bad frames", v1::Error::INVALID_ARGUMENT,
       [&] {
         v1::EnvConfig c = small_config();
         c.set_frames(0);
         client.make(c);
       }},
      {"bad map", v1::Error::INVALID_ARGUMENT,
       [&] {
         v1::EnvConfig c;
         c.set_map_data("#####\n#Rxx#\n");
         client.make(c);
       }},
      {"too many copies", v1::Error::RESOURCE_EXHAUSTED, [&] { client.make(small_config(), 17); }},
      {"copy out of range", v1::Error::NOT_FOUND, [&] { client.render(h, 2); }},
      {"reset copy out of range", v1::Error::NOT_FOUND,
       [&] { client.reset(h, std::nullopt, std::vector<int>{5}); }},
      {"ended copy", v1::Error::FAILED_PRECONDITION,
       [&] {
         client.step(h, std::vector<std::uint8_t>{4, 4});
         client.step(h, good);
       }},
  };
  for (const Case& k : cases) {
    INFO(k.what);
    CHECK(server_error_of(k.call) == k.code);
    CHECK(client.ping() > 0ns);
  }
  CHECK(client.reset(h).num_copies == 2);
  CHECK(client.step(h, good).infos[0].steps == 1);
  CHECK(server.running());
}

TEST_CASE("a field at fault is named: config.<name> for configurations") {
  ServerProcess server(SVC_SERVER_BINARY);
  svc::Client client(server.endpoint());
  v1::EnvConfig c = small_config();
  c.set_view_radius(100);
  try {
    client.make(c);
    FAIL("accepted view_radius 100");
  } catch (const svc::ServerError& e) {
    CHECK(e.code() == v1::Error::INVALID_ARGUMENT);
    CHECK(e.field() == "config.view_radius");
  }
}

TEST_CASE("another client's handle is PERMISSION_DENIED, and stays its owner's") {
  ServerProcess server(SVC_SERVER_BINARY);
  svc::Client alice(server.endpoint());
  svc::Client bob(server.endpoint());
  const auto h = alice.make(small_config()).handle;
  alice.reset(h);
  const std::vector<std::uint8_t> a = {2};
  CHECK(server_error_of([&] { bob.step(h, a); }) == v1::Error::PERMISSION_DENIED);
  CHECK(server_error_of([&] { bob.render(h); }) == v1::Error::PERMISSION_DENIED);
  CHECK(server_error_of([&] { bob.close(h); }) == v1::Error::PERMISSION_DENIED);
  CHECK(alice.step(h, a).infos[0].steps == 1);
}

TEST_CASE("a malformed endpoint is an error naming it and the form expected") {
  for (const std::string endpoint : {"garbage", "tcp://127.0.0.1"}) {
    INFO(endpoint);
    CHECK_THROWS_WITH(svc::Client(endpoint),
                      Catch::Contains("'" + endpoint + "'") && Catch::Contains("tcp://HOST:PORT"));
  }
}

TEST_CASE("a call to a dead endpoint is a TimeoutError within the deadline") {
  int port;
  {
    // A port a server just had: nothing listens on it now.
    ServerProcess gone(SVC_SERVER_BINARY);
    port = gone.port();
  }
  svc::ClientOptions options;
  options.deadline = 300ms;
  svc::Client client("tcp://127.0.0.1:" + std::to_string(port), options);
  for (int attempt = 0; attempt < 2; ++attempt) {
    const auto start = std::chrono::steady_clock::now();
    CHECK_THROWS_AS(client.make(small_config()), svc::TimeoutError);
    const auto took = std::chrono::steady_clock::now() - start;
    CHECK(took >= 300ms);
    CHECK(took < 300ms + 2s);
  }
}

TEST_CASE("a server that hangs is a TimeoutError, once it answers, stale replies are dropped") {
  ServerProcess server(SVC_SERVER_BINARY);
  svc::ClientOptions options;
  options.deadline = 500ms;
  svc::Client client(server.endpoint(), options);
  const auto h = client.make(small_config()).handle;
  client.reset(h);
  ::kill(server.pid(), SIGSTOP);
  const std::vector<std::uint8_t> right = {2};
  const auto start = std::chrono::steady_clock::now();
  CHECK_THROWS_AS(client.step(h, right), svc::TimeoutError);
  CHECK(std::chrono::steady_clock::now() - start < 500ms + 2s);
  ::kill(server.pid(), SIGCONT);
  // The server may still answer the step it was given before it hung; that reply is stale
  // and must not be taken for the answer to this one.
  const std::vector<std::uint8_t> down = {3};
  svc::Batch b;
  for (int attempt = 0; attempt < 5; ++attempt) {
    try {
      b = client.step(h, down);
      break;
    } catch (const svc::TimeoutError&) {
    }
  }
  REQUIRE(b.num_copies == 1);
  CHECK((b.infos[0].steps == 1 || b.infos[0].steps == 2));
  const svc::Batch again = client.step(h, down);
  CHECK(again.infos[0].steps == b.infos[0].steps + 1);
}

TEST_CASE("after a server restart the client reconnects and the old handle is NOT_FOUND") {
  svc::ClientOptions options;
  options.deadline = 2s;
  auto server = std::make_unique<ServerProcess>(SVC_SERVER_BINARY);
  const int port = server->port();
  svc::Client client(server->endpoint(), options);
  const auto old = client.make(small_config()).handle;
  client.reset(old);
  server->kill();
  server = std::make_unique<ServerProcess>(SVC_SERVER_BINARY, std::vector<std::string>{}, port);
  std::optional<v1::Error::Code> code;
  for (int attempt = 0; attempt < 5 && !code; ++attempt) {
    try {
      client.reset(old);
      FAIL("the new server served the old handle");
    } catch (const svc::ServerError& e) {
      code = e.code();
    } catch (const svc::TimeoutError&) {
      // The request went to the dead connection; the next attempt uses a fresh socket.
    }
  }
  REQUIRE(code);
  CHECK(*code == v1::Error::NOT_FOUND);
  const auto fresh = client.make(small_config()).handle;
  CHECK(client.reset(fresh).num_copies == 1);
}

TEST_CASE("send_step and receive_step pipeline steps in order") {
  ServerProcess server(SVC_SERVER_BINARY);
  svc::Client client(server.endpoint());
  const auto a = client.make(small_config(), 2, 1).handle;
  const auto b = client.make(small_config(), 3, 2).handle;
  client.reset(a);
  client.reset(b);
  client.send_step(a, std::vector<std::uint8_t>{0, 0});
  client.send_step(b, std::vector<std::uint8_t>{1, 1, 1});
  CHECK_THROWS_AS(client.ping(), std::logic_error);
  CHECK(client.receive_step().num_copies == 2);
  CHECK(client.receive_step().num_copies == 3);
  CHECK_THROWS_AS(client.receive_step(), std::logic_error);
  client.send_step(a, std::vector<std::uint8_t>{9, 0});
  CHECK_THROWS_AS(client.receive_step(), svc::ServerError);
  CHECK(client.ping() > 0ns);
}

// A learner updates between send_step and receive_step, and a slow update may outlast the
// deadline: the reply that came meanwhile is the server's answer in time, not a timeout
// (before, a ppo update of 2048 samples under an emulated CPU "lost the server" this way).
TEST_CASE("a step reply that came while the caller was busy past the deadline is received") {
  ServerProcess server(SVC_SERVER_BINARY);
  svc::ClientOptions options;
  options.deadline = 300ms;
  svc::Client client(server.endpoint(), options);
  const auto h = client.make(small_config(), 2, 1).handle;
  client.reset(h);
  client.send_step(h, std::vector<std::uint8_t>{0, 1});
  std::this_thread::sleep_for(900ms);
  CHECK(client.receive_step().num_copies == 2);
  CHECK(client.ping() > 0ns);
}

TEST_CASE("step into a reused Batch gives what step by value gives, whatever the copy count") {
  ServerProcess server(SVC_SERVER_BINARY);
  svc::Client client(server.endpoint());
  svc::Batch reused;
  for (int copies : {40, 3, 17}) {
    const auto a = client.make(small_config(), copies, 77).handle;
    const auto b = client.make(small_config(), copies, 77).handle;
    client.reset(a);
    client.reset(b);
    std::uint32_t state = 5;
    for (int t = 0; t < 30; ++t) {
      const auto actions = random_actions(copies, state, 5);
      client.step(a, actions, reused);
      const svc::Batch fresh = client.step(b, actions);
      REQUIRE(reused.num_copies == copies);
      REQUIRE(reused.observations == fresh.observations);
      REQUIRE(reused.rewards == fresh.rewards);
      REQUIRE(reused.terminated == fresh.terminated);
      REQUIRE(reused.infos.size() == fresh.infos.size());
      REQUIRE(reused.infos.back().steps == fresh.infos.back().steps);
      REQUIRE(reused.final_copies == fresh.final_copies);
    }
  }
}
