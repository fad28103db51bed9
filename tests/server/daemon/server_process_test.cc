// svc-server as a real process on a free loopback port, talked to over raw ZeroMQ sockets:
// what the socket loop adds to the core (framing, envelopes, flags, signals, reaping).
#include "server_process.h"

#include <signal.h>

#include <catch2/catch.hpp>
#include <chrono>
#include <cstdlib>
#include <string>
#include <thread>
#include <zmq.hpp>

#include "raw_dealer.h"
#include "svc/client/client.h"

namespace {

namespace v1 = svc::v1;
using svc::testing::RawDealer;
using svc::testing::ServerProcess;
using namespace std::chrono_literals;

v1::Request ping(std::uint64_t id) {
  v1::Request r;
  r.set_request_id(id);
  std::string payload = "p";
  payload += std::to_string(id);  // not "p" + ...: GCC 12 warns falsely (-Wrestrict) on that
  r.mutable_ping()->set_payload(payload);
  return r;
}

bool wait_for_log(ServerProcess& server, const std::string& text, std::chrono::seconds within) {
  const auto deadline = std::chrono::steady_clock::now() + within;
  while (std::chrono::steady_clock::now() < deadline) {
    if (server.log().find(text) != std::string::npos) return true;
    std::this_thread::sleep_for(20ms);
  }
  return false;
}

}  // namespace

TEST_CASE("--help lists the flags and exits 0") {
  const std::string cmd = std::string(SVC_SERVER_BINARY) + " --help > /dev/null";
  CHECK(std::system(cmd.c_str()) == 0);
  const std::string bad = std::string(SVC_SERVER_BINARY) + " --no-such-flag 2> /dev/null";
  CHECK(std::system(bad.c_str()) != 0);
}

TEST_CASE("garbage and misframed messages over the wire get errors, then a ping works") {
  ServerProcess server(SVC_SERVER_BINARY);
  RawDealer d(server.endpoint());
  d.send({"\xde\xad\xbe\xef garbage"});
  auto frames = d.receive();
  REQUIRE(frames.size() == 1);
  v1::Response r;
  REQUIRE(r.ParseFromString(frames[0]));
  CHECK(r.request_id() == 0);
  REQUIRE(r.has_error());
  CHECK(r.error().code() == v1::Error::INVALID_ARGUMENT);

  d.send({ping(1).SerializeAsString(), ping(2).SerializeAsString()});  // two frames, one message
  frames = d.receive();
  REQUIRE(frames.size() == 1);
  REQUIRE(r.ParseFromString(frames[0]));
  REQUIRE(r.has_error());
  CHECK(r.error().code() == v1::Error::INVALID_ARGUMENT);

  r = d.round_trip(ping(3));
  CHECK(r.request_id() == 3);
  REQUIRE(r.has_ping());
  CHECK(r.ping().payload() == "p3");
  CHECK(server.running());
}

TEST_CASE("replies come in request order, one per request") {
  ServerProcess server(SVC_SERVER_BINARY);
  RawDealer d(server.endpoint());
  for (std::uint64_t i = 1; i <= 50; ++i) {
    d.send({i % 7 == 0 ? std::string("junk") : ping(i).SerializeAsString()});
  }
  for (std::uint64_t i = 1; i <= 50; ++i) {
    const auto frames = d.receive();
    REQUIRE(frames.size() == 1);
    v1::Response r;
    REQUIRE(r.ParseFromString(frames[0]));
    CHECK(r.request_id() == (i % 7 == 0 ? 0 : i));
    CHECK(r.has_error() == (i % 7 == 0));
  }
}

TEST_CASE("a REQ socket is served too, its envelope kept") {
  ServerProcess server(SVC_SERVER_BINARY);
  RawDealer req(server.endpoint(), zmq::socket_type::req);
  const v1::Response r = req.round_trip(ping(7));
  CHECK(r.request_id() == 7);
  CHECK(r.has_ping());
}

TEST_CASE("a message over --max-message-bytes never reaches the server, which goes on") {
  ServerProcess server(SVC_SERVER_BINARY, {"--max-message-bytes", "4096"});
  {
    RawDealer d(server.endpoint());
    v1::Request big = ping(1);
    big.mutable_ping()->set_payload(std::string(10000, 'x'));
    d.send({big.SerializeAsString()});
    CHECK(d.receive(1500ms).empty());
  }
  svc::Client client(server.endpoint());
  CHECK(client.hello().limits().max_message_bytes() == 4096);
  CHECK(client.ping().count() > 0);
}

TEST_CASE("limits set on the command line are announced and enforced") {
  ServerProcess server(SVC_SERVER_BINARY, {"--max-copies-total", "6", "--max-copies-per-handle",
                                           "4", "--max-grid-side", "16", "--idle-timeout", "77"});
  svc::Client client(server.endpoint());
  const auto& limits = client.hello().limits();
  CHECK(limits.max_copies_total() == 6);
  CHECK(limits.max_copies_per_handle() == 4);
  CHECK(limits.max_grid_side() == 16);
  CHECK(limits.idle_timeout_s() == 77);
  v1::EnvConfig config;
  config.set_height(16);
  config.set_width(16);
  const auto expect_exhausted = [&](const v1::EnvConfig& c, int copies, const std::string& field) {
    try {
      client.make(c, copies);
      FAIL("make of " << copies << " copies was accepted");
    } catch (const svc::ServerError& e) {
      CHECK(e.code() == v1::Error::RESOURCE_EXHAUSTED);
      CHECK(e.field() == field);
    }
  };
  expect_exhausted(config, 5, "num_copies");
  client.make(config, 4);
  expect_exhausted(config, 3, "num_copies");
  v1::EnvConfig wide = config;
  wide.set_width(17);
  expect_exhausted(wide, 1, "config.width");
  CHECK(client.make(config, 2).handle != 0);
}

TEST_CASE("the memory limit takes a unit, is announced, and refuses a make over it") {
  ServerProcess server(SVC_SERVER_BINARY, {"--max-memory-total", "16MiB"});
  svc::Client client(server.endpoint());
  CHECK(client.hello().limits().max_memory_total() == 16u << 20);
  CHECK_THAT(server.log(), Catch::Contains(std::to_string(16u << 20) + " bytes of copies total"));
  // 16 copies of 100 x 100 with the memory observation hold ~5 MB; 64 would be ~20 MB.
  v1::EnvConfig memory;
  memory.set_observation(v1::OBSERVATION_MODE_MEMORY);
  memory.set_memory_compass(1);
  const auto kept = client.make(memory, 16).handle;
  try {
    client.make(memory, 48);
    FAIL("a make over --max-memory-total was accepted");
  } catch (const svc::ServerError& e) {
    CHECK(e.code() == v1::Error::RESOURCE_EXHAUSTED);
    CHECK(e.field() == "num_copies");
    CHECK_THAT(e.what(), Catch::Contains("16 MiB"));
  }
  // The refusal lost nothing: the first handle steps on.
  client.reset(kept);
  CHECK(client.step(kept, std::vector<std::uint8_t>(16, 0)).num_copies == 16);
}

TEST_CASE("a --max-memory-total that is no size is refused at start-up") {
  const std::string bad = std::string(SVC_SERVER_BINARY) + " --max-memory-total lots 2> /dev/null";
  CHECK(std::system(bad.c_str()) != 0);
}

TEST_CASE("a handle idle past --idle-timeout is reaped and logged, then it is NOT_FOUND") {
  ServerProcess server(SVC_SERVER_BINARY, {"--idle-timeout", "1"});
  svc::Client client(server.endpoint());
  v1::EnvConfig config;
  config.set_height(10);
  config.set_width(10);
  const auto kept = client.make(config).handle;
  const auto idle = client.make(config).handle;
  client.reset(kept);
  REQUIRE(wait_for_log(server, "reap handle " + std::to_string(idle), 20s));
  try {
    client.reset(idle);
    FAIL("the reaped handle was still served");
  } catch (const svc::ServerError& e) {
    CHECK(e.code() == v1::Error::NOT_FOUND);
  }
  CHECK(client.make(config).handle != 0);
}

TEST_CASE("SIGTERM and SIGINT stop the server with exit code 0") {
  const int sig = GENERATE(SIGTERM, SIGINT);
  ServerProcess server(SVC_SERVER_BINARY);
  svc::Client client(server.endpoint());
  client.make(v1::EnvConfig{});
  ::kill(server.pid(), sig);
  const auto deadline = std::chrono::steady_clock::now() + 20s;
  while (server.running() && std::chrono::steady_clock::now() < deadline) {
    std::this_thread::sleep_for(10ms);
  }
  REQUIRE_FALSE(server.running());
  CHECK(server.stop() == 0);
  CHECK_THAT(server.log(), Catch::Contains("stopping"));
}

TEST_CASE("the start-up line names the version, the endpoint and the limits") {
  ServerProcess server(SVC_SERVER_BINARY, {"--max-copies-total", "321"});
  const std::string log = server.log();
  CHECK_THAT(log, Catch::Contains(server.endpoint()));
  CHECK_THAT(log, Catch::Contains("321 copies total"));
  CHECK_THAT(log, Catch::Contains("svc-server 0."));
}

TEST_CASE("a string that is not UTF-8 is refused without flooding the server's log") {
  ServerProcess server(SVC_SERVER_BINARY);
  RawDealer d(server.endpoint());
  v1::Request hello;
  hello.set_request_id(4);
  hello.mutable_hello()->set_protocol_version(1);
  hello.mutable_hello()->set_client_name("ok");
  std::string bytes = hello.SerializeAsString();
  bytes.replace(bytes.find("ok"), 2, "\xff\xfe");
  for (int i = 0; i < 20; ++i) {
    d.send({bytes});
    const auto frames = d.receive();
    REQUIRE(frames.size() == 1);
    v1::Response r;
    REQUIRE(r.ParseFromString(frames[0]));
    REQUIRE(r.has_error());
    CHECK(r.error().code() == v1::Error::INVALID_ARGUMENT);
  }
  CHECK(d.round_trip(ping(5)).has_ping());
  CHECK(server.log().find("libprotobuf") == std::string::npos);
}
