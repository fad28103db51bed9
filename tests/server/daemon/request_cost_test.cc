// Which requests the socket thread serves itself (quick) and which go to a worker (slow):
// what decides whether one client's request can hold up another's step.
#include "svc/daemon/request_cost.h"

#include <catch2/catch.hpp>
#include <string>

#include "svc/daemon/server_core.h"

namespace {

using svc::daemon::kQuickRequestNs;
using svc::daemon::ServerCore;
namespace v1 = svc::v1;

struct Core {
  ServerCore core{{}, 1, nullptr};

  v1::Response send(const v1::Request& r) {
    v1::Response response;
    REQUIRE(response.ParseFromString(core.handle("alice", r.SerializeAsString())));
    return response;
  }
  std::uint64_t make(const v1::EnvConfig& config, int copies) {
    v1::Request r;
    r.mutable_make()->mutable_config()->CopyFrom(config);
    r.mutable_make()->set_num_copies(copies);
    const v1::Response response = send(r);
    REQUIRE(response.has_make());
    return response.make().handle();
  }
  std::uint64_t step_cost(std::uint64_t handle, int copies) const {
    v1::Request r;
    r.mutable_step()->set_handle(handle);
    r.mutable_step()->set_actions(std::string(copies, '\0'));
    return core.cost_ns("alice", r);
  }
};

v1::EnvConfig side(int n) {
  v1::EnvConfig c;
  c.set_height(n);
  c.set_width(n);
  return c;
}

v1::Request render(std::uint64_t handle) {
  v1::Request r;
  r.mutable_render()->set_handle(handle);
  return r;
}

}  // namespace

TEST_CASE("hello, ping and a training-sized step are quick") {
  Core c;
  v1::Request hello;
  hello.mutable_hello();
  CHECK(c.core.cost_ns("alice", hello) <= kQuickRequestNs);
  const std::uint64_t h = c.make(side(12), 16);
  c.send([&] {
    v1::Request r;
    r.mutable_reset()->set_handle(h);
    return r;
  }());
  CHECK(c.step_cost(h, 16) <= kQuickRequestNs);
  CHECK(c.step_cost(h, 16) > 0);
}

TEST_CASE("a big make, a big render and a step of 4096 copies are slow") {
  Core c;
  v1::Request make;
  make.mutable_make()->mutable_config()->CopyFrom(side(512));
  CHECK(c.core.cost_ns("alice", make) > kQuickRequestNs);

  v1::EnvConfig picture = side(512);
  picture.set_cell_px(8);
  const std::uint64_t big = c.make(picture, 1);
  CHECK(c.core.cost_ns("alice", render(big)) > kQuickRequestNs);
  v1::EnvConfig thumbnail = side(12);
  thumbnail.set_cell_px(1);
  const std::uint64_t small = c.make(thumbnail, 1);
  CHECK(c.core.cost_ns("alice", render(small)) <= kQuickRequestNs);

  const std::uint64_t many = c.make({}, 4096);
  CHECK(c.step_cost(many, 4096) > kQuickRequestNs);
}

TEST_CASE("a step in memory mode costs more than the default one of as many copies") {
  Core c;
  v1::EnvConfig memory;
  memory.set_observation(v1::OBSERVATION_MODE_MEMORY);
  const std::uint64_t plain = c.make({}, 1024), remembering = c.make(memory, 1024);
  CHECK(c.step_cost(remembering, 1024) > 3 * c.step_cost(plain, 1024));
  // A thousand default copies are served on the socket thread; in memory mode they are not.
  CHECK(c.step_cost(plain, 1024) <= kQuickRequestNs);
  CHECK(c.step_cost(remembering, 1024) > kQuickRequestNs);
}

TEST_CASE("a request the server will refuse is quick") {
  Core c;
  v1::Request r;
  r.mutable_render()->set_handle(12345);  // no such handle
  CHECK(c.core.cost_ns("alice", r) <= kQuickRequestNs);
  const std::uint64_t h = c.make(side(512), 1);
  CHECK(c.core.cost_ns("mallory", render(h)) <= kQuickRequestNs);  // not hers
}
