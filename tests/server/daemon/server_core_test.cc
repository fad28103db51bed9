// svc_server_core driven in-process, bytes in and bytes out, as the socket loop drives it.
#include "svc/daemon/server_core.h"

#include <catch2/catch.hpp>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "svc/sim/vector_env.h"

namespace {

using svc::daemon::Clock;
using svc::daemon::Limits;
using svc::daemon::ServerCore;
namespace v1 = svc::v1;

struct Core {
  explicit Core(Limits limits = {}, int threads = 1) : core(limits, threads, nullptr) {}

  v1::Response send(const v1::Request& request, const std::string& client = "alice",
                    Clock::time_point now = Clock::now()) {
    return send_bytes(request.SerializeAsString(), client, now);
  }
  v1::Response send_bytes(const std::string& bytes, const std::string& client = "alice",
                          Clock::time_point now = Clock::now()) {
    v1::Response response;
    REQUIRE(response.ParseFromString(core.handle(client, bytes, now)));
    return response;
  }
  std::uint64_t make(v1::EnvConfig config, int copies = 1, std::uint64_t seed = 7,
                     v1::AutoresetMode mode = v1::AUTORESET_MODE_NEXT_STEP,
                     const std::string& client = "alice", Clock::time_point now = Clock::now()) {
    v1::Request r;
    r.set_request_id(++id);
    r.mutable_make()->mutable_config()->CopyFrom(config);
    r.mutable_make()->set_num_copies(copies);
    r.mutable_make()->set_seed(seed);
    r.mutable_make()->set_autoreset(mode);
    const v1::Response response = send(r, client, now);
    INFO(response.DebugString());
    REQUIRE(response.has_make());
    return response.make().handle();
  }
  v1::Response reset(std::uint64_t handle, const std::string& client = "alice",
                     Clock::time_point now = Clock::now()) {
    v1::Request r;
    r.set_request_id(++id);
    r.mutable_reset()->set_handle(handle);
    return send(r, client, now);
  }
  v1::Response step(std::uint64_t handle, const std::string& actions,
                    const std::string& client = "alice", Clock::time_point now = Clock::now()) {
    v1::Request r;
    r.set_request_id(++id);
    r.mutable_step()->set_handle(handle);
    r.mutable_step()->set_actions(actions);
    return send(r, client, now);
  }
  bool ping_ok() {
    v1::Request r;
    r.set_request_id(++id);
    r.mutable_ping()->set_payload("still there?");
    const v1::Response response = send(r);
    return response.has_ping() && response.ping().payload() == "still there?" &&
           response.request_id() == id;
  }

  ServerCore core;
  std::uint64_t id = 0;
};

v1::EnvConfig small_config() {
  v1::EnvConfig c;
  c.set_height(12);
  c.set_width(12);
  c.set_max_steps(50);
  return c;
}

void require_error(const v1::Response& r, v1::Error::Code code, const std::string& field = "") {
  INFO(r.DebugString());
  REQUIRE(r.has_error());
  CHECK(r.error().code() == code);
  CHECK_FALSE(r.error().message().empty());
  if (!field.empty()) CHECK(r.error().field() == field);
}

std::string actions_of(int n, std::uint8_t a) {
  return std::string(std::size_t(n), char(a));
}

}  // namespace

TEST_CASE("hello answers the protocol version, the release and the configured limits") {
  Limits limits;
  limits.max_copies_total = 100;
  limits.max_grid_side = 64;
  limits.idle_timeout_s = 42;
  Core c(limits);
  v1::Request r;
  r.set_request_id(5);
  r.mutable_hello()->set_protocol_version(1);
  const v1::Response response = c.send(r);
  REQUIRE(response.has_hello());
  CHECK(response.request_id() == 5);
  CHECK(response.hello().protocol_version() == 1);
  CHECK(response.hello().server_version() == std::string(svc::daemon::server_version()));
  CHECK(response.hello().limits().max_copies_total() == 100);
  CHECK(response.hello().limits().max_grid_side() == 64);
  CHECK(response.hello().limits().idle_timeout_s() == 42);
}

TEST_CASE("a client of another protocol version is told both versions") {
  Core c;
  v1::Request r;
  r.set_request_id(1);
  r.mutable_hello()->set_protocol_version(2);
  const v1::Response response = c.send(r);
  require_error(response, v1::Error::FAILED_PRECONDITION, "protocol_version");
  CHECK_THAT(response.error().message(),
             Catch::Contains("version 2") && Catch::Contains("version 1"));
  CHECK(c.ping_ok());
}

TEST_CASE("bytes that are not a request get INVALID_ARGUMENT with id 0, and serving goes on") {
  Core c;
  v1::Request make;
  make.set_request_id(9);
  make.mutable_make()->mutable_config()->set_map_data(std::string(300, 'd'));
  const std::string whole = make.SerializeAsString();
  const std::vector<std::string> garbage = {"\xff\xff\xff\xff\xff", std::string("\x0a\x80", 2),
                                            whole.substr(0, whole.size() / 2),
                                            std::string(1000, '\x07')};
  for (const std::string& bytes : garbage) {
    const v1::Response response = c.send_bytes(bytes);
    CHECK(response.request_id() == 0);
    require_error(response, v1::Error::INVALID_ARGUMENT);
    CHECK(c.ping_ok());
  }
  CHECK(c.core.requests_refused() == garbage.size());
}

TEST_CASE("a request without payload is INVALID_ARGUMENT, an unknown kind UNIMPLEMENTED") {
  Core c;
  v1::Request empty;
  empty.set_request_id(3);
  require_error(c.send(empty), v1::Error::INVALID_ARGUMENT, "payload");
  // Field 99, length-delimited, 2 bytes: what a newer client's new request kind looks like.
  std::string future = empty.SerializeAsString() + std::string("\x9a\x06\x02\x08\x01", 5);
  const v1::Response response = c.send_bytes(future);
  CHECK(response.request_id() == 3);
  require_error(response, v1::Error::UNIMPLEMENTED);
  CHECK(c.ping_ok());
}

TEST_CASE("make answers a full spec that resolves the configuration") {
  Core c;
  v1::Request r;
  r.set_request_id(1);
  *r.mutable_make()->mutable_config() = small_config();
  r.mutable_make()->set_num_copies(3);
  r.mutable_make()->set_seed(11);
  r.mutable_make()->set_autoreset(v1::AUTORESET_MODE_SAME_STEP);
  const v1::Response response = c.send(r);
  REQUIRE(response.has_make());
  CHECK(response.make().handle() != 0);
  const v1::EnvSpec& spec = response.make().spec();
  CHECK(std::vector<std::uint32_t>(spec.observation_shape().begin(),
                                   spec.observation_shape().end()) ==
        std::vector<std::uint32_t>{4, 11, 11});
  CHECK(spec.observation_dtype() == v1::DTYPE_UINT8);
  CHECK(spec.observation_low() == 0);
  CHECK(spec.observation_high() == 255);
  CHECK(spec.num_actions() == 5);
  CHECK(std::vector<std::string>(spec.action_names().begin(), spec.action_names().end()) ==
        std::vector<std::string>{"UP", "LEFT", "RIGHT", "DOWN", "STOP"});
  CHECK(spec.reward_min() < 0);
  CHECK(spec.reward_max() == Approx(1.0));
  CHECK(spec.max_steps() == 50);
  CHECK(spec.num_copies() == 3);
  CHECK(spec.seed() == 11);
  CHECK(spec.autoreset() == v1::AUTORESET_MODE_SAME_STEP);
  CHECK(spec.config().height() == 12);
  CHECK(spec.config().generator() == v1::GENERATOR_PAPER);
  CHECK(spec.config().view_radius() == 5);
  CHECK(spec.config().frames() == 4);
  CHECK(spec.config().reward_dirt() == 1.0);
  CHECK(spec.config().has_cell_px());
  CHECK_FALSE(spec.config().has_map_data());
}

TEST_CASE("reset and step give the bytes of an in-process VectorEnv, on one thread or two") {
  const int threads = GENERATE(1, 2);
  const int copies = GENERATE(1, 5, 300);
  Core c(Limits{}, threads);
  const std::uint64_t h = c.make(small_config(), copies, 123);
  svc::sim::Config config;
  config.height = config.width = 12;
  config.max_steps = 50;
  svc::sim::VectorEnv local(config, copies, 123);
  local.reset();
  const v1::Response reset = c.reset(h);
  REQUIRE(reset.has_reset());
  CHECK(reset.reset().batch().observations() ==
        std::string(local.observations().begin(), local.observations().end()));
  std::uint32_t lcg = 1;
  for (int t = 0; t < 60; ++t) {
    std::string actions(copies, '\0');
    for (auto& a : actions) a = char((lcg = lcg * 1664525u + 1013904223u) >> 29) % 4;
    local.step({reinterpret_cast<const std::uint8_t*>(actions.data()), actions.size()});
    const v1::Response response = c.step(h, actions);
    REQUIRE(response.has_step());
    const v1::Batch& b = response.step().batch();
    REQUIRE(b.num_copies() == std::uint32_t(copies));
    REQUIRE(b.observations() ==
            std::string(local.observations().begin(), local.observations().end()));
    for (int i = 0; i < copies; ++i) {
      REQUIRE(b.rewards(i) == local.rewards()[i]);
      REQUIRE(b.terminated(i) == bool(local.terminated()[i]));
      REQUIRE(b.truncated(i) == bool(local.truncated()[i]));
      REQUIRE(b.infos().steps(i) == local.infos()[i].steps);
      REQUIRE(b.infos().cleaned(i) == local.infos()[i].cleaned);
      REQUIRE(b.infos().episode_return(i) == local.infos()[i].episode_return);
      REQUIRE(b.infos().coverage(i) == local.infos()[i].coverage());
    }
  }
}

// ResetRequest.seeds: what a copy reset with seed s shows is the whole map (its render) and
// the view of a one-copy handle reset with seed s.
namespace {

v1::Response reset_seeds(Core& c, std::uint64_t h, const std::vector<std::uint64_t>& seeds,
                         const std::vector<std::uint32_t>& copies = {}) {
  v1::Request r;
  r.set_request_id(++c.id);
  r.mutable_reset()->set_handle(h);
  for (std::uint64_t s : seeds) r.mutable_reset()->add_seeds(s);
  for (std::uint32_t k : copies) r.mutable_reset()->add_copies(k);
  return c.send(r);
}

std::string picture(Core& c, std::uint64_t h, std::uint32_t copy) {
  v1::Request r;
  r.set_request_id(++c.id);
  r.mutable_render()->set_handle(h);
  r.mutable_render()->set_copy(copy);
  r.mutable_render()->set_format(v1::RENDER_FORMAT_RGB);
  const v1::Response response = c.send(r);
  REQUIRE(response.has_render());
  return response.render().data();
}

// Copy `copy` of `h` against a fresh one-copy handle reset with `seed`.
void require_seeded(Core& c, std::uint64_t h, std::uint32_t copy, std::uint64_t seed,
                    const v1::Batch& batch) {
  const std::uint64_t single = c.make(small_config(), 1, seed + 1000);
  v1::Request r;
  r.set_request_id(++c.id);
  r.mutable_reset()->set_handle(single);
  r.mutable_reset()->set_seed(seed);
  const v1::Response alone = c.send(r);
  REQUIRE(alone.has_reset());
  const std::size_t size = alone.reset().batch().observations().size();
  CAPTURE(copy, seed);
  CHECK(batch.observations().substr(copy * size, size) == alone.reset().batch().observations());
  CHECK(batch.infos().initial_dirt(int(copy)) == alone.reset().batch().infos().initial_dirt(0));
  CHECK(picture(c, h, copy) == picture(c, single, 0));
}

}  // namespace

TEST_CASE("per-copy seeds: each copy shows the map its own seed gives a fresh handle") {
  Core c;
  const std::uint64_t h = c.make(small_config(), 4, 77);
  const std::vector<std::uint64_t> seeds = {50, 7, 123456789, ~std::uint64_t{0}};
  const v1::Response all = reset_seeds(c, h, seeds);
  REQUIRE(all.has_reset());
  CHECK(all.reset().seeds_applied());
  for (std::uint32_t i = 0; i < 4; ++i) require_seeded(c, h, i, seeds[i], all.reset().batch());

  // With `copies`, one seed per entry; the other copies go on as they were.
  const std::string copy1 = picture(c, h, 1), copy3 = picture(c, h, 3);
  const v1::Response some = reset_seeds(c, h, {9, 10}, {2, 0});
  REQUIRE(some.has_reset());
  require_seeded(c, h, 2, 9, some.reset().batch());
  require_seeded(c, h, 0, 10, some.reset().batch());
  CHECK(picture(c, h, 1) == copy1);
  CHECK(picture(c, h, 3) == copy3);
  CHECK_FALSE(c.reset(h).reset().seeds_applied());  // no seeds, none applied
}

TEST_CASE(
    "per-copy seeds of the wrong count, or with seed, are INVALID_ARGUMENT and change nothing") {
  Core c;
  const std::uint64_t h = c.make(small_config(), 3, 5);
  REQUIRE(c.reset(h).has_reset());
  const auto pictures = [&] {
    return std::vector<std::string>{picture(c, h, 0), picture(c, h, 1), picture(c, h, 2)};
  };
  const std::vector<std::string> before = pictures();
  require_error(reset_seeds(c, h, {1, 2}), v1::Error::INVALID_ARGUMENT, "seeds");
  require_error(reset_seeds(c, h, {1, 2, 3, 4}), v1::Error::INVALID_ARGUMENT, "seeds");
  require_error(reset_seeds(c, h, {1, 2}, {0}), v1::Error::INVALID_ARGUMENT, "seeds");
  v1::Request both;
  both.mutable_reset()->set_handle(h);
  both.mutable_reset()->set_seed(4);
  both.mutable_reset()->add_seeds(1);
  both.mutable_reset()->add_seeds(2);
  both.mutable_reset()->add_seeds(3);
  require_error(c.send(both), v1::Error::INVALID_ARGUMENT, "seeds");
  // A bad copy index after good ones: nothing reset, not even the good ones.
  require_error(reset_seeds(c, h, {1, 2}, {0, 3}), v1::Error::NOT_FOUND, "copies[1]");
  CHECK(pictures() == before);
  CHECK(c.ping_ok());
}

TEST_CASE("stepping before the first reset is FAILED_PRECONDITION") {
  Core c;
  const std::uint64_t h = c.make(small_config());
  require_error(c.step(h, actions_of(1, 0)), v1::Error::FAILED_PRECONDITION);
  REQUIRE(c.reset(h).has_reset());
  CHECK(c.step(h, actions_of(1, 0)).has_step());
}

TEST_CASE("wrong action counts and values are INVALID_ARGUMENT and change nothing") {
  Core c;
  const std::uint64_t h = c.make(small_config(), 3);
  const std::string before = c.reset(h).reset().batch().observations();
  require_error(c.step(h, actions_of(2, 0)), v1::Error::INVALID_ARGUMENT, "actions");
  require_error(c.step(h, actions_of(4, 0)), v1::Error::INVALID_ARGUMENT, "actions");
  require_error(c.step(h, std::string("\x01\x05\x01", 3)), v1::Error::INVALID_ARGUMENT,
                "actions[1]");
  require_error(c.step(h, std::string("\x01\x01\xff", 3)), v1::Error::INVALID_ARGUMENT,
                "actions[2]");
  const v1::Response ok = c.step(h, actions_of(3, 0));
  REQUIRE(ok.has_step());
  for (int i = 0; i < 3; ++i) CHECK(ok.step().batch().infos().steps(i) == 1);
  CHECK(before.size() == ok.step().batch().observations().size());
}

TEST_CASE("unknown handles are NOT_FOUND and other clients' handles PERMISSION_DENIED") {
  Core c;
  const std::uint64_t h = c.make(small_config(), 1, 7, v1::AUTORESET_MODE_NEXT_STEP, "alice");
  require_error(c.reset(h + 1000), v1::Error::NOT_FOUND, "handle");
  require_error(c.reset(h, "bob"), v1::Error::PERMISSION_DENIED, "handle");
  v1::Request close;
  close.mutable_close()->set_handle(h);
  require_error(c.send(close, "bob"), v1::Error::PERMISSION_DENIED, "handle");
  CHECK(c.reset(h, "alice").has_reset());
  CHECK(c.send(close, "alice").has_close());
  require_error(c.reset(h, "alice"), v1::Error::NOT_FOUND);
  require_error(c.send(close, "alice"), v1::Error::NOT_FOUND);
}

TEST_CASE("a bad configuration is INVALID_ARGUMENT naming config.<field>") {
  Core c;
  struct Case {
    std::string field;
    void (*set)(v1::EnvConfig&);
  };
  const std::vector<Case> cases = {
      {"config.height", [](v1::EnvConfig& x) { x.set_height(3); }},
      {"config.width", [](v1::EnvConfig& x) { x.set_width(5000); }},
      {"config.height", [](v1::EnvConfig& x) { x.set_height(4000000000u); }},
      {"config.view_radius", [](v1::EnvConfig& x) { x.set_view_radius(0); }},
      {"config.frames", [](v1::EnvConfig& x) { x.set_frames(99); }},
      {"config.memory_levels", [](v1::EnvConfig& x) { x.set_memory_levels(0); }},
      {"config.memory_levels", [](v1::EnvConfig& x) { x.set_memory_levels(6); }},
      {"config.cell_px", [](v1::EnvConfig& x) { x.set_cell_px(0); }},
      {"config.generator", [](v1::EnvConfig& x) { x.set_generator(v1::Generator(77)); }},
      {"config.observation", [](v1::EnvConfig& x) { x.set_observation(v1::ObservationMode(9)); }},
      {"config.collision", [](v1::EnvConfig& x) { x.set_collision(v1::Collision(5)); }},
      {"config.map_data", [](v1::EnvConfig& x) { x.set_generator(v1::GENERATOR_FILE); }},
      {"config.map_data", [](v1::EnvConfig& x) { x.set_map_data("not a map at all\x01"); }},
      {"config.reward_dirt",
       [](v1::EnvConfig& x) { x.set_reward_dirt(std::numeric_limits<double>::quiet_NaN()); }},
  };
  for (const Case& k : cases) {
    v1::Request r;
    r.set_request_id(1);
    k.set(*r.mutable_make()->mutable_config());
    INFO(k.field);
    require_error(c.send(r), v1::Error::INVALID_ARGUMENT, k.field);
    CHECK(c.ping_ok());
  }
  v1::Request r;
  r.mutable_make()->set_autoreset(v1::AutoresetMode(12));
  require_error(c.send(r), v1::Error::INVALID_ARGUMENT, "autoreset");
  CHECK(c.core.handles().size() == 0);
}

TEST_CASE("a text map in map_data is served, its size overriding height and width") {
  Core c;
  const std::string map =
      "##########\n"
      "#R.dddd..#\n"
      "#..dBdd..#\n"
      "#........#\n"
      "#dd....dd#\n"
      "#dd....dd#\n"
      "#........#\n"
      "##########\n";
  v1::EnvConfig config;
  config.set_map_data(map);  // no generator: a map sent is the map to use
  v1::Request r;
  *r.mutable_make()->mutable_config() = config;
  const v1::Response response = c.send(r);
  INFO(response.DebugString());
  REQUIRE(response.has_make());
  CHECK(response.make().spec().config().generator() == v1::GENERATOR_FILE);
  CHECK(response.make().spec().config().height() == 8);
  CHECK(response.make().spec().config().width() == 10);
  const v1::Response reset = c.reset(response.make().handle());
  REQUIRE(reset.has_reset());
  CHECK(reset.reset().batch().infos().initial_dirt(0) == 15);

  // The same valid map with another generator named would be ignored: it is refused, saying
  // why, and nothing is made.
  for (const auto other : {v1::GENERATOR_PAPER, v1::GENERATOR_ROOMS}) {
    v1::Request both;
    *both.mutable_make()->mutable_config() = config;
    both.mutable_make()->mutable_config()->set_generator(other);
    const v1::Response refused = c.send(both);
    INFO(refused.DebugString());
    REQUIRE(refused.has_error());
    CHECK(refused.error().code() == v1::Error::INVALID_ARGUMENT);
    CHECK(refused.error().field() == "config.map_data");
    CHECK_THAT(refused.error().message(), Catch::Contains("names another generator"));
  }
  CHECK(c.core.handles().size() == 1);
}

TEST_CASE("limits are RESOURCE_EXHAUSTED, and freeing copies makes room again") {
  Limits limits;
  limits.max_copies_per_handle = 8;
  limits.max_copies_total = 12;
  limits.max_grid_side = 32;
  limits.max_cells_total = 20 * 12 * 12;
  Core c(limits);
  v1::Request r;
  *r.mutable_make()->mutable_config() = small_config();
  r.mutable_make()->set_num_copies(9);
  require_error(c.send(r), v1::Error::RESOURCE_EXHAUSTED, "num_copies");
  const std::uint64_t a = c.make(small_config(), 8);
  r.mutable_make()->set_num_copies(5);
  require_error(c.send(r), v1::Error::RESOURCE_EXHAUSTED, "num_copies");
  c.make(small_config(), 4);
  r.mutable_make()->set_num_copies(1);
  r.mutable_make()->mutable_config()->set_height(40);
  require_error(c.send(r), v1::Error::RESOURCE_EXHAUSTED, "config.height");
  v1::Request close;
  close.mutable_close()->set_handle(a);
  REQUIRE(c.send(close).has_close());
  CHECK(c.core.handles().copies_total() == 4);
  // Three copies of 30 x 30 pass every copy and side limit but not the cells left.
  v1::EnvConfig big = small_config();
  big.set_height(30);
  big.set_width(30);
  r.mutable_make()->mutable_config()->CopyFrom(big);
  r.mutable_make()->set_num_copies(3);
  require_error(c.send(r), v1::Error::RESOURCE_EXHAUSTED, "num_copies");
  c.make(small_config(), 8);
  CHECK(c.core.handles().copies_total() == 12);
}

TEST_CASE("a make is charged the memory its copies hold, not only their cells") {
  // 8 x 8 maps seen from radius 32 with five levels and the compass: 64 cells a copy, but
  // ~1.2 MB of observation, explored map and its block grids.
  v1::EnvConfig wide = small_config();
  wide.set_height(8);
  wide.set_width(8);
  wide.set_view_radius(32);
  wide.set_observation(v1::OBSERVATION_MODE_MEMORY);
  wide.set_memory_levels(5);
  wide.set_memory_compass(1);
  Limits limits;
  limits.max_memory_total = 64ull << 20;
  Core c(limits);
  // Far below every copy and cell limit, over the memory one.
  v1::Request r;
  *r.mutable_make()->mutable_config() = wide;
  r.mutable_make()->set_num_copies(64);
  const v1::Response refused = c.send(r);
  require_error(refused, v1::Error::RESOURCE_EXHAUSTED, "num_copies");
  CHECK_THAT(refused.error().message(), Catch::Contains("64 MiB"));
  CHECK_THAT(refused.error().message(), Catch::Contains("view_radius"));
  CHECK(c.core.handles().size() == 0);
  CHECK(c.core.handles().in_use().bytes == 0);
  // Each copy is charged at least what it holds, and the handle's charge is what is in use.
  const std::uint64_t a = c.make(wide, 8);
  const auto used = c.core.handles().in_use();
  CHECK(used.copies == 8);
  CHECK(used.cells == 8 * 64);
  CHECK(used.bytes >= c.core.handles().find_own(a, "alice")->env->heap_bytes());
  CHECK(used.bytes < limits.max_memory_total);
  // The default map of the same server fits beside it; closing gives the bytes back.
  c.make(small_config(), 8);
  v1::Request close;
  close.mutable_close()->set_handle(a);
  REQUIRE(c.send(close).has_close());
  CHECK(c.core.handles().in_use().bytes < used.bytes);
  CHECK(c.core.handles().in_use().copies == 8);
}

TEST_CASE("handles idle past the timeout are reaped, used ones are not") {
  Limits limits;
  limits.idle_timeout_s = 10;
  Core c(limits);
  const auto t0 = Clock::now();
  const std::uint64_t idle =
      c.make(small_config(), 2, 1, v1::AUTORESET_MODE_NEXT_STEP, "alice", t0);
  const std::uint64_t busy =
      c.make(small_config(), 1, 1, v1::AUTORESET_MODE_NEXT_STEP, "alice", t0);
  REQUIRE(c.reset(busy, "alice", t0 + std::chrono::seconds(8)).has_reset());
  CHECK(c.core.reap_idle(t0 + std::chrono::seconds(9)) == 0);
  CHECK(c.core.reap_idle(t0 + std::chrono::seconds(11)) == 1);
  require_error(c.reset(idle, "alice", t0 + std::chrono::seconds(11)), v1::Error::NOT_FOUND);
  CHECK(c.reset(busy, "alice", t0 + std::chrono::seconds(11)).has_reset());
  CHECK(c.core.handles().copies_total() == 1);
}

TEST_CASE("autoreset disabled: stepping an ended copy is FAILED_PRECONDITION until reset") {
  Core c;
  const std::uint64_t h = c.make(small_config(), 2, 3, v1::AUTORESET_MODE_DISABLED);
  REQUIRE(c.reset(h).has_reset());
  const v1::Response stop = c.step(h, std::string("\x04\x00", 2));
  REQUIRE(stop.has_step());
  CHECK(stop.step().batch().terminated(0));
  CHECK_FALSE(stop.step().batch().terminated(1));
  const v1::Response again = c.step(h, std::string("\x00\x00", 2));
  require_error(again, v1::Error::FAILED_PRECONDITION, "actions[0]");
  v1::Request reset;
  reset.mutable_reset()->set_handle(h);
  reset.mutable_reset()->add_copies(0);
  REQUIRE(c.send(reset).has_reset());
  const v1::Response ok = c.step(h, std::string("\x00\x00", 2));
  REQUIRE(ok.has_step());
  CHECK(ok.step().batch().infos().steps(0) == 1);
  CHECK(ok.step().batch().infos().steps(1) == 2);
  reset.mutable_reset()->add_copies(2);
  require_error(c.send(reset), v1::Error::NOT_FOUND);
}

TEST_CASE("same-step autoreset carries the ended episode's last observation and info") {
  Core c;
  const std::uint64_t h = c.make(small_config(), 3, 5, v1::AUTORESET_MODE_SAME_STEP);
  REQUIRE(c.reset(h).has_reset());
  REQUIRE(c.step(h, actions_of(3, 0)).has_step());
  const v1::Response r = c.step(h, std::string("\x01\x04\x01", 3));
  REQUIRE(r.has_step());
  const v1::Batch& b = r.step().batch();
  REQUIRE(b.final_copies_size() == 1);
  CHECK(b.final_copies(0) == 1);
  CHECK(b.terminated(1));
  CHECK(b.final_infos().steps(0) == 2);
  CHECK(b.infos().steps(1) == 0);
  CHECK(b.final_observations().size() == 4 * 11 * 11);
}

TEST_CASE("render gives PNG or raw RGB of the right size, a bad copy is NOT_FOUND") {
  Core c;
  const std::uint64_t h = c.make(small_config(), 2);
  v1::Request r;
  r.mutable_render()->set_handle(h);
  require_error(c.send(r), v1::Error::FAILED_PRECONDITION);  // nothing to draw before reset
  REQUIRE(c.reset(h).has_reset());
  const v1::Response png = c.send(r);
  REQUIRE(png.has_render());
  CHECK(png.render().format() == v1::RENDER_FORMAT_PNG);
  CHECK(png.render().data().substr(0, 8) == std::string("\x89PNG\r\n\x1a\n", 8));
  CHECK(png.render().height() == 12 * 8);
  r.mutable_render()->set_format(v1::RENDER_FORMAT_RGB);
  const v1::Response rgb = c.send(r);
  REQUIRE(rgb.has_render());
  CHECK(rgb.render().data().size() ==
        std::size_t(rgb.render().height()) * rgb.render().width() * 3);
  CHECK(rgb.render().width() > rgb.render().height());
  r.mutable_render()->set_copy(2);
  require_error(c.send(r), v1::Error::NOT_FOUND, "copy");
  r.mutable_render()->set_copy(0);
  r.mutable_render()->set_format(v1::RenderFormat(8));
  require_error(c.send(r), v1::Error::INVALID_ARGUMENT, "format");
}

TEST_CASE("a PNG map claiming a huge size is refused from its header, before decoding") {
  Limits limits;
  limits.max_grid_side = 64;
  Core c(limits);
  const auto png_header = [](std::uint32_t h, std::uint32_t w) {
    std::string b("\x89PNG\r\n\x1a\n\x00\x00\x00\x0dIHDR", 16);
    for (std::uint32_t v : {w, h}) {
      for (int shift = 24; shift >= 0; shift -= 8) b += char((v >> shift) & 0xff);
    }
    return b + std::string("\x08\x02\x00\x00\x00", 5) + std::string(64, '\0');
  };
  v1::Request r;
  r.mutable_make()->mutable_config()->set_map_data(png_header(30000, 30000));
  require_error(c.send(r), v1::Error::INVALID_ARGUMENT, "config.map_data");
  r.mutable_make()->mutable_config()->set_map_data(png_header(100, 20));
  require_error(c.send(r), v1::Error::RESOURCE_EXHAUSTED, "config.map_data");
  r.mutable_make()->mutable_config()->set_map_data(png_header(20, 20));  // right size, no pixels
  require_error(c.send(r), v1::Error::INVALID_ARGUMENT, "config.map_data");
  CHECK(c.ping_ok());
}
