// svc-server's socket loop with slow and quick requests mixed, over loopback: a slow request
// of one client does not hold up another's quick ones, and every client still gets exactly
// one reply per request, in its request order, its own and nobody else's.
#include <signal.h>

#include <catch2/catch.hpp>
#include <chrono>
#include <cstring>
#include <functional>
#include <string>
#include <thread>
#include <vector>

#include "raw_dealer.h"
#include "server_process.h"
#include "svc/client/client.h"
#include "svc/daemon/env_config.h"
#include "svc/sim/random.h"
#include "svc/sim/vector_env.h"

namespace {

namespace v1 = svc::v1;
using svc::testing::RawDealer;
using svc::testing::ServerProcess;
using namespace std::chrono_literals;

v1::EnvConfig config(int side, int max_steps = 0) {
  v1::EnvConfig c;
  c.set_height(side);
  c.set_width(side);
  if (max_steps) c.set_max_steps(max_steps);
  return c;
}

// 512 x 512 at 8 pixels a cell: a 4096 x 8192 picture, seconds of drawing and PNG encoding.
v1::EnvConfig big_picture() {
  v1::EnvConfig c = config(512);
  c.set_cell_px(8);
  return c;
}

// What a client thread found wrong. Catch2's assertions may only be made on the test's own
// thread, so the clients of a concurrent test note their problems and the test checks them.
struct Problems {
  std::vector<std::string> found;
  // False, noting `what`, when `ok` is not.
  bool expect(bool ok, const std::string& what) {
    if (!ok) found.push_back(what);
    return ok;
  }
  std::string text() const {
    std::string all;
    for (const auto& f : found) all += f + "\n";
    return all;
  }
};

// A client that sends requests without waiting for their replies, then reads them all and
// checks that they are its own, one each, in the order sent. Its ids are unique to it.
class Pipeline {
 public:
  Pipeline(const std::string& endpoint, int client, Problems& problems)
      : dealer_(endpoint), next_id_(std::uint64_t(client + 1) << 32), problems_(problems) {}

  std::uint64_t send(v1::Request request) {
    request.set_request_id(++next_id_);
    dealer_.send({request.SerializeAsString()});
    sent_.push_back(std::move(request));
    return next_id_;
  }
  v1::Response round_trip(v1::Request request) {
    send(std::move(request));
    auto replies = receive_all();
    return replies.empty() ? v1::Response() : replies.front();
  }

  // Every reply to what was sent, checked against its request; then nothing more comes.
  // Stops at the first that is missing or wrong, with fewer replies than requests.
  std::vector<v1::Response> receive_all() {
    std::vector<v1::Response> replies;
    for (const v1::Request& request : sent_) {
      const auto frames = dealer_.receive(60s);
      v1::Response r;
      const std::string about = "request " + std::to_string(request.request_id()) + " (kind " +
                                std::to_string(request.payload_case()) + "): ";
      if (!problems_.expect(frames.size() == 1 && r.ParseFromString(frames[0]),
                            about + "no reply, or not one Response") ||
          !problems_.expect(r.request_id() == request.request_id() && !r.has_error() &&
                                int(r.payload_case()) == int(request.payload_case()),
                            about + "answered by " + r.ShortDebugString().substr(0, 300))) {
        break;
      }
      replies.push_back(std::move(r));
    }
    sent_.clear();
    problems_.expect(dealer_.receive(50ms).empty(), "a reply more than the requests");
    return replies;
  }

 private:
  RawDealer dealer_;
  std::uint64_t next_id_;
  Problems& problems_;
  std::vector<v1::Request> sent_;
};

v1::Request make(const v1::EnvConfig& c, int copies, std::uint64_t seed) {
  v1::Request r;
  r.mutable_make()->mutable_config()->CopyFrom(c);
  r.mutable_make()->set_num_copies(copies);
  r.mutable_make()->set_seed(seed);
  return r;
}
v1::Request reset(std::uint64_t h) {
  v1::Request r;
  r.mutable_reset()->set_handle(h);
  return r;
}
v1::Request step(std::uint64_t h, const std::vector<std::uint8_t>& actions) {
  v1::Request r;
  r.mutable_step()->set_handle(h);
  r.mutable_step()->set_actions(actions.data(), actions.size());
  return r;
}
v1::Request render(std::uint64_t h) {
  v1::Request r;
  r.mutable_render()->set_handle(h);
  return r;
}
v1::Request close(std::uint64_t h) {
  v1::Request r;
  r.mutable_close()->set_handle(h);
  return r;
}
v1::Request ping(const std::string& payload) {
  v1::Request r;
  r.mutable_ping()->set_payload(payload);
  return r;
}

// A reset 512 x 512 copy to render slowly, made and reset with request ids 1 and 2.
std::uint64_t picture_handle(RawDealer& d) {
  v1::Request r = make(big_picture(), 1, 1);
  r.set_request_id(1);
  const std::uint64_t picture = d.round_trip(r).make().handle();
  r = reset(picture);
  r.set_request_id(2);
  REQUIRE(d.round_trip(r).has_reset());
  return picture;
}

// The batch is what an in-process VectorEnv gives after the same calls.
void check_batch(const v1::Batch& batch, const svc::sim::VectorEnv& expected, Problems& problems,
                 const std::string& what) {
  if (!problems.expect(batch.observations().size() == expected.observations().size() &&
                           batch.rewards_size() == expected.size() &&
                           batch.infos().steps_size() == expected.size(),
                       what + ": " + std::to_string(batch.observations().size()) +
                           " observation bytes, " + std::to_string(batch.rewards_size()) +
                           " rewards")) {
    return;
  }
  problems.expect(std::memcmp(batch.observations().data(), expected.observations().data(),
                              expected.observations().size()) == 0,
                  what + ": other observations");
  for (int i = 0; i < expected.size(); ++i) {
    if (!problems.expect(batch.rewards(i) == expected.rewards()[i] &&
                             batch.infos().steps(i) == expected.infos()[i].steps,
                         what + ": copy " + std::to_string(i) + "'s reward or step count")) {
      return;
    }
  }
}

std::vector<std::uint8_t> moves(int n, svc::sim::Random& random) {
  std::vector<std::uint8_t> a(n);
  for (auto& x : a) x = static_cast<std::uint8_t>(random.below(4));
  return a;
}

// A training loop: one small copy, 120 steps and a few pings sent at once.
void light_client(const std::string& endpoint, int client, Problems& problems) {
  Pipeline p(endpoint, client, problems);
  const v1::EnvConfig c = config(12, 40);
  const std::uint64_t h = p.round_trip(make(c, 1, client)).make().handle();
  svc::sim::VectorEnv expected(svc::daemon::to_sim_config(c), 1, client);
  expected.reset();
  check_batch(p.round_trip(reset(h)).reset().batch(), expected, problems, "reset");
  svc::sim::Random random(client);
  std::vector<std::vector<std::uint8_t>> actions;
  for (int t = 0; t < 120; ++t) {
    actions.push_back(moves(1, random));
    p.send(step(h, actions.back()));
    if (t % 10 == 0) p.send(ping("light " + std::to_string(t)));
  }
  const auto replies = p.receive_all();
  std::size_t t = 0;
  for (const v1::Response& r : replies) {
    if (!r.has_step()) continue;
    expected.step(actions[t]);
    check_batch(r.step().batch(), expected, problems, "step " + std::to_string(t));
    ++t;
  }
  problems.expect(t == actions.size(), std::to_string(t) + " steps answered");
}

// Slow and quick requests mixed in one pipeline: the quick ones wait their turn behind the
// slow ones of the same client.
void heavy_client(const std::string& endpoint, int client, Problems& problems) {
  Pipeline p(endpoint, client, problems);
  const v1::EnvConfig many = config(100);
  constexpr int kCopies = 256;
  const std::uint64_t batch = p.round_trip(make(many, kCopies, client)).make().handle();
  const std::uint64_t picture = p.round_trip(make(big_picture(), 1, client)).make().handle();
  svc::sim::VectorEnv expected(svc::daemon::to_sim_config(many), kCopies, client);
  svc::sim::Random random(client);
  std::vector<std::vector<std::uint8_t>> actions;
  p.send(reset(batch));
  for (int t = 0; t < 3; ++t) p.send(step(batch, actions.emplace_back(moves(kCopies, random))));
  p.send(reset(picture));
  p.send(render(picture));
  p.send(ping("after the render"));
  p.send(step(batch, actions.emplace_back(moves(kCopies, random))));
  p.send(close(picture));
  p.send(ping("after the close"));
  const auto replies = p.receive_all();
  if (!problems.expect(replies.size() == 10, std::to_string(replies.size()) + " replies")) return;
  problems.expect(replies[5].render().width() == 8 * (512 + 512), "the render's width");
  problems.expect(replies[6].ping().payload() == "after the render", "the ping after the render");
  problems.expect(replies[9].ping().payload() == "after the close", "the ping after the close");
  expected.reset();
  check_batch(replies[0].reset().batch(), expected, problems, "reset");
  const std::size_t steps_at[] = {1, 2, 3, 7};
  for (std::size_t k = 0; k < 4; ++k) {
    expected.step(actions[k]);
    check_batch(replies[steps_at[k]].step().batch(), expected, problems,
                "step " + std::to_string(k));
  }
  p.round_trip(close(batch));
}

}  // namespace

TEST_CASE("a slow request of one client does not hold up another client's quick ones") {
  ServerProcess server(SVC_SERVER_BINARY);
  RawDealer heavy(server.endpoint());
  const std::uint64_t picture = picture_handle(heavy);
  svc::Client light(server.endpoint());
  const std::uint64_t h = light.make(config(12)).handle;
  light.reset(h);

  v1::Request r = render(picture);
  r.set_request_id(3);
  heavy.send({r.SerializeAsString()});
  // The render takes the best part of a second; these few steps take milliseconds, and are
  // all answered before it, never behind it.
  const std::vector<std::uint8_t> right = {2};
  for (int i = 0; i < 10; ++i) light.step(h, right);
  light.ping();
  CHECK(heavy.receive(0ms).empty());
  const v1::Response rendered = heavy.receive_response(60s);
  CHECK(rendered.request_id() == 3);
  CHECK(rendered.has_render());
}

TEST_CASE("slow and quick requests mixed: one reply per request, in order, none misrouted") {
  ServerProcess server(SVC_SERVER_BINARY);
  std::vector<Problems> problems(6);
  std::vector<std::thread> clients;
  for (int c = 0; c < 2; ++c) {
    clients.emplace_back(heavy_client, server.endpoint(), c, std::ref(problems[c]));
  }
  for (int c = 2; c < 6; ++c) {
    clients.emplace_back(light_client, server.endpoint(), c, std::ref(problems[c]));
  }
  for (auto& t : clients) t.join();
  for (int c = 0; c < 6; ++c) {
    INFO((c < 2 ? "heavy" : "light") << " client " << c << ":\n" << problems[c].text());
    CHECK(problems[c].found.empty());
  }
  CHECK(server.running());
}

TEST_CASE("too many requests waiting behind a slow one are refused in order, and kept apart") {
  ServerProcess server(SVC_SERVER_BINARY);
  RawDealer d(server.endpoint());
  const std::uint64_t picture = picture_handle(d);
  v1::Request r = render(picture);
  r.set_request_id(3);
  d.send({r.SerializeAsString()});
  // Fewer than ZeroMQ's send high-water mark (1000): replies past it would be dropped.
  constexpr int kPings = 800;
  for (int i = 0; i < kPings; ++i) {
    v1::Request p = ping("p");
    p.set_request_id(4 + i);
    d.send({p.SerializeAsString()});
  }
  CHECK(d.receive_response(60s).has_render());
  int answered = 0, refused = 0;
  for (int i = 0; i < kPings; ++i) {
    const v1::Response reply = d.receive_response();
    REQUIRE(reply.request_id() == std::uint64_t(4 + i));
    if (reply.has_error()) {
      CHECK(reply.error().code() == v1::Error::RESOURCE_EXHAUSTED);
      ++refused;
    } else {
      CHECK(reply.ping().payload() == "p");
      ++answered;
    }
  }
  // 500 may wait; the render lasts long enough for all of them to arrive meanwhile.
  CHECK(answered == 500);
  CHECK(refused == kPings - 500);
  v1::Request last = ping("still there?");
  last.set_request_id(9999);
  CHECK(d.round_trip(last).ping().payload() == "still there?");
}

TEST_CASE("SIGTERM during a slow request: it is finished and answered, then exit 0") {
  ServerProcess server(SVC_SERVER_BINARY, {"--log-level", "debug"});
  RawDealer d(server.endpoint());
  const std::uint64_t picture = picture_handle(d);
  v1::Request r = render(picture);
  r.set_request_id(3);
  d.send({r.SerializeAsString()});
  const auto deadline = std::chrono::steady_clock::now() + 20s;
  while (server.log().find("render 3 of") == std::string::npos &&
         std::chrono::steady_clock::now() < deadline) {
    std::this_thread::sleep_for(5ms);
  }
  REQUIRE_THAT(server.log(), Catch::Contains("to a worker"));
  ::kill(server.pid(), SIGTERM);
  const v1::Response rendered = d.receive_response(60s);
  CHECK(rendered.request_id() == 3);
  CHECK(rendered.has_render());
  CHECK(server.stop(30s) == 0);
  CHECK_THAT(server.log(), Catch::Contains("stopping"));
}
