// Faults: a client killed mid-episode, the server killed and restarted, a client that never
// reads its replies, oversized and truncated messages. Each against a real svc-server over
// loopback, with the server's resident memory read from /proc.
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <catch2/catch.hpp>
#include <chrono>
#include <fstream>
#include <sstream>
#include <string>
#include <thread>
#include <vector>
#include <zmq.hpp>

#include "eventually.h"
#include "server_process.h"
#include "svc/client/client.h"
#include "svc/v1/svc.pb.h"

using namespace std::chrono_literals;
using svc::testing::eventually;
using svc::testing::ServerProcess;

namespace {

// Under AddressSanitizer freed memory waits in ASan's quarantine instead of going back to the
// allocator, so resident memory says nothing about the server: the sanitized suite checks
// that the faults are survived, the plain suite also checks the memory.
#if defined(__SANITIZE_ADDRESS__)
constexpr bool kMemoryMeasurable = false;
#else
constexpr bool kMemoryMeasurable = true;
#endif

long rss_kib(pid_t pid) {
  std::ifstream in("/proc/" + std::to_string(pid) + "/status");
  std::string line;
  while (std::getline(in, line)) {
    if (line.rfind("VmRSS:", 0) == 0) return std::stol(line.substr(6));
  }
  return -1;
}

// Waits until `ok()` or `within` passes; true if it held.
std::string serialized(std::uint64_t id, const auto& fill) {
  svc::v1::Request r;
  r.set_request_id(id);
  fill(r);
  return r.SerializeAsString();
}

svc::v1::EnvConfig big_world() {
  svc::v1::EnvConfig c;
  c.set_height(100);
  c.set_width(100);
  c.set_collision(svc::v1::COLLISION_BUMP);
  return c;
}

// A raw DEALER, for what a well-behaved client would never send.
struct RawClient {
  zmq::context_t context{1};
  zmq::socket_t socket{context, zmq::socket_type::dealer};
  explicit RawClient(const std::string& endpoint) {
    socket.set(zmq::sockopt::linger, 0);
    socket.connect(endpoint);
  }
  bool receive(svc::v1::Response& out, std::chrono::milliseconds within) {
    zmq::pollitem_t items[] = {{socket.handle(), 0, ZMQ_POLLIN, 0}};
    zmq::poll(items, 1, within);
    zmq::message_t reply;
    if (!(items[0].revents & ZMQ_POLLIN) || !socket.recv(reply, zmq::recv_flags::dontwait))
      return false;
    return out.ParseFromArray(reply.data(), static_cast<int>(reply.size()));
  }
};

}  // namespace

TEST_CASE("a client killed mid-episode has its copies reaped and the memory comes back",
          "[faults]") {
  ServerProcess server(SVC_SERVER_BINARY, {"--idle-timeout", "2"});
  {
    svc::Client warm(server.endpoint());
    warm.hello();
  }
  const long baseline = rss_kib(server.pid());
  const pid_t child = fork();
  REQUIRE(child >= 0);
  if (child == 0) {
    // The doomed client: makes 256 copies of 100x100, steps them, and dies without a word.
    svc::Client client(server.endpoint());
    auto made = client.make(big_world(), 256, 1);
    client.reset(made.handle);
    std::vector<std::uint8_t> actions(256, 3);
    for (int i = 0; i < 5; ++i) client.step(made.handle, actions);
    raise(SIGKILL);
  }
  int status = 0;
  waitpid(child, &status, 0);
  REQUIRE(WIFSIGNALED(status));
  const long peak = rss_kib(server.pid());
  INFO("server RSS: baseline " << baseline << " KiB, with the dead client's copies " << peak
                               << " KiB");
  REQUIRE(peak > baseline + 8 * 1024);  // the copies were really there
  CHECK(eventually([&] { return server.log().find("reap") != std::string::npos; }, 15s));
  if (kMemoryMeasurable) {
    CHECK(eventually([&] { return rss_kib(server.pid()) < baseline + 4 * 1024; }, 10s));
  }
  INFO("after reaping " << rss_kib(server.pid()) << " KiB");
  svc::Client after(server.endpoint());
  CHECK(after.ping().count() > 0);
}

TEST_CASE("a server killed and restarted: every client errors in time, then reconnects",
          "[faults]") {
  auto server = std::make_unique<ServerProcess>(SVC_SERVER_BINARY);
  const int port = server->port();
  constexpr int kClients = 8;
  svc::ClientOptions options;
  options.deadline = 1500ms;
  std::vector<std::unique_ptr<svc::Client>> clients;
  std::vector<std::uint64_t> handles;
  svc::v1::EnvConfig small;
  small.set_height(12);
  small.set_width(12);
  for (int i = 0; i < kClients; ++i) {
    clients.push_back(std::make_unique<svc::Client>(server->endpoint(), options));
    handles.push_back(clients.back()->make(small, 2, i).handle);
    clients.back()->reset(handles.back());
  }
  server->kill();

  std::vector<double> waited(kClients, -1);
  std::vector<std::thread> threads;
  const std::vector<std::uint8_t> actions(2, 3);
  for (int i = 0; i < kClients; ++i) {
    threads.emplace_back([&, i] {
      const auto t0 = std::chrono::steady_clock::now();
      try {
        clients[i]->step(handles[i], actions);
      } catch (const svc::TimeoutError&) {
        waited[i] = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      }
    });
  }
  for (auto& t : threads) t.join();
  for (int i = 0; i < kClients; ++i) {
    INFO("client " << i);
    CHECK(waited[i] >= 1.4);  // the deadline, not an instant failure
    CHECK(waited[i] < 3.0);   // and not a hang
  }

  server = std::make_unique<ServerProcess>(SVC_SERVER_BINARY, std::vector<std::string>{}, port);
  for (int i = 0; i < kClients; ++i) {
    INFO("client " << i);
    try {
      clients[i]->step(handles[i], actions);
      FAIL("the restarted server knew a handle of the old one");
    } catch (const svc::ServerError& e) {
      CHECK(e.code() == svc::v1::Error::NOT_FOUND);
    }
    const auto made = clients[i]->make(small, 2, i);
    clients[i]->reset(made.handle);
    CHECK(clients[i]->step(made.handle, actions).num_copies == 2);
  }
}

TEST_CASE("a client that never reads its replies cannot grow the server's memory", "[faults]") {
  ServerProcess server(SVC_SERVER_BINARY);
  RawClient greedy(server.endpoint());
  svc::v1::Response response;
  greedy.socket.send(zmq::buffer(serialized(1, [](auto& r) {
    r.mutable_make()->set_num_copies(64);
    *r.mutable_make()->mutable_config() = big_world();
  })));
  REQUIRE(greedy.receive(response, 10s));
  REQUIRE(response.has_make());
  const std::uint64_t handle = response.make().handle();
  greedy.socket.send(
      zmq::buffer(serialized(2, [&](auto& r) { r.mutable_reset()->set_handle(handle); })));
  REQUIRE(greedy.receive(response, 10s));
  const long baseline = rss_kib(server.pid());

  // 6000 steps of 64 copies: 6000 replies of ~35 KB, 200 MB if the server kept them all.
  const std::string step = serialized(3, [&](auto& r) {
    r.mutable_step()->set_handle(handle);
    r.mutable_step()->set_actions(std::string(64, '\x03'));
  });
  int sent = 0;
  for (int i = 0; i < 6000; ++i) {
    if (greedy.socket.send(zmq::buffer(step), zmq::send_flags::dontwait)) ++sent;
    if (i % 500 == 0) std::this_thread::sleep_for(20ms);
  }
  std::this_thread::sleep_for(2s);
  const long after = rss_kib(server.pid());
  INFO("sent " << sent << " unread steps; server RSS " << baseline << " -> " << after << " KiB");
  CHECK(sent > 1000);
  if (kMemoryMeasurable) CHECK(after - baseline < 96 * 1024);
  svc::Client other(server.endpoint());
  CHECK(other.ping().count() > 0);  // and everyone else is still served
}

TEST_CASE("oversized and truncated messages are refused without memory growth", "[faults]") {
  ServerProcess server(SVC_SERVER_BINARY, {"--max-message-bytes", "65536"});
  {
    svc::Client warm(server.endpoint());
    warm.ping();
  }
  const long baseline = rss_kib(server.pid());
  {
    RawClient big(server.endpoint());
    const std::string huge(1 << 20, 'x');
    for (int i = 0; i < 20; ++i) {
      big.socket.send(zmq::buffer(huge), zmq::send_flags::dontwait);
      std::this_thread::sleep_for(20ms);
    }
    svc::v1::Response response;
    CHECK_FALSE(big.receive(response, 500ms));  // dropped by ZeroMQ, never answered
  }
  RawClient cut(server.endpoint());
  const std::string whole = serialized(9, [](auto& r) {
    r.mutable_make()->set_num_copies(2);
    r.mutable_make()->mutable_config()->set_height(40);
  });
  int refused = 0;
  for (int i = 0; i < 2000; ++i) {
    cut.socket.send(zmq::buffer(whole.substr(0, whole.size() / 2 + i % 3)));
    svc::v1::Response response;
    if (cut.receive(response, 5s) && response.has_error() &&
        response.error().code() == svc::v1::Error::INVALID_ARGUMENT)
      ++refused;
  }
  CHECK(refused == 2000);
  const long after = rss_kib(server.pid());
  INFO("server RSS " << baseline << " -> " << after << " KiB");
  if (kMemoryMeasurable) CHECK(after - baseline < 8 * 1024);
  svc::Client other(server.endpoint());
  CHECK(other.ping().count() > 0);
}
