// The memory observation over the wire: what svc::Client receives from a real svc-server is
// byte for byte what the simulator library computes in process for the same seed and
// actions, same-step final observations included, with its shape in the EnvSpec; and a bad
// memory_levels is refused naming the field.
#include <catch2/catch.hpp>
#include <string>
#include <vector>

#include "bytes.h"
#include "server_process.h"
#include "svc/client/client.h"
#include "svc/sim/render.h"
#include "svc/sim/vector_env.h"

namespace {

namespace v1 = svc::v1;
using svc::testing::bytes;
using svc::testing::ServerProcess;

}  // namespace

TEST_CASE("memory observations over the wire are the library's, final ones included") {
  ServerProcess server(SVC_SERVER_BINARY);
  svc::Client client(server.endpoint());
  // Set by name, as `svc-agent --set observation=memory --set memory_levels=3` does.
  v1::EnvConfig config;
  svc::sim::Config local_config;
  for (const auto& [name, value] :
       std::vector<std::pair<std::string, std::string>>{{"height", "20"},
                                                        {"width", "17"},
                                                        {"generator", "rooms"},
                                                        {"view_radius", "4"},
                                                        {"max_steps", "60"},
                                                        {"observation", "memory"},
                                                        {"memory_levels", "3"}}) {
    svc::set_config_field(config, name, value);
    local_config.set(name, value);
  }
  const int copies = 6;
  const svc::Made made = client.make(config, copies, 77, v1::AUTORESET_MODE_SAME_STEP);
  const v1::EnvSpec& spec = made.spec;
  CHECK(std::vector<std::uint32_t>(spec.observation_shape().begin(),
                                   spec.observation_shape().end()) ==
        std::vector<std::uint32_t>{20, 9, 9});
  CHECK(spec.observation_high() == 255);
  CHECK(spec.config().observation() == v1::OBSERVATION_MODE_MEMORY);
  CHECK(spec.config().memory_levels() == 3);

  svc::sim::VectorEnv local(local_config, copies, 77, svc::sim::Autoreset::kSameStep);
  local.reset();
  const svc::Batch first = client.reset(made.handle);
  REQUIRE(first.observation_size == 20 * 9 * 9);
  REQUIRE(bytes(first.observations) == bytes(local.observations()));
  // The render gains the explored-map panel: world, sensor view, explored map.
  const svc::Rendered picture = client.render(made.handle, 2, v1::RENDER_FORMAT_RGB);
  CHECK(picture.height == 20 * 8);
  CHECK(picture.width == 17 * 8 + 20 * 8 + 17 * 8);
  const svc::sim::Image want =
      svc::sim::render(local.config(), local.env(2).world(), local.env(2).explored());
  CHECK(picture.data == std::string(want.rgb.begin(), want.rgb.end()));
  std::uint32_t state = 5;
  int finals = 0;
  for (int t = 0; t < 200; ++t) {
    std::vector<std::uint8_t> actions(copies);
    // Mostly moves, a STOP now and then.
    for (auto& a : actions) {
      state = state * 1664525u + 1013904223u;
      a = static_cast<std::uint8_t>((state >> 16) % 40 == 0 ? 4 : (state >> 8) % 4);
    }
    local.step(actions);
    const svc::Batch b = client.step(made.handle, actions);
    REQUIRE(bytes(b.observations) == bytes(local.observations()));
    const std::vector<int> ended = local.final_copies();
    REQUIRE(b.final_copies == ended);
    for (std::size_t j = 0; j < ended.size(); ++j) {
      REQUIRE(bytes({b.final_observations.data() + j * b.observation_size, b.observation_size}) ==
              bytes(local.final_observation(ended[j])));
    }
    finals += static_cast<int>(ended.size());
  }
  CHECK(finals >= 3 * copies);  // truncation at 60 steps alone ends every copy three times
}

TEST_CASE("memory_levels out of 1..5 is INVALID_ARGUMENT naming config.memory_levels") {
  ServerProcess server(SVC_SERVER_BINARY);
  svc::Client client(server.endpoint());
  for (std::uint32_t levels : {0u, 6u}) {
    v1::EnvConfig c;
    c.set_height(12);
    c.set_width(12);
    c.set_observation(v1::OBSERVATION_MODE_MEMORY);
    c.set_memory_levels(levels);
    try {
      client.make(c);
      FAIL("accepted memory_levels " << levels);
    } catch (const svc::ServerError& e) {
      CHECK(e.code() == v1::Error::INVALID_ARGUMENT);
      CHECK(e.field() == "config.memory_levels");
      CHECK_THAT(e.what(), Catch::Contains("1..5"));
    }
  }
  // The server carries on.
  v1::EnvConfig ok;
  ok.set_height(12);
  ok.set_width(12);
  ok.set_observation(v1::OBSERVATION_MODE_MEMORY);
  CHECK(client.make(ok).spec.observation_shape(0) == 26);
}

TEST_CASE("the compass over the wire is the library's, and memory_compass 2 is INVALID_ARGUMENT") {
  ServerProcess server(SVC_SERVER_BINARY);
  svc::Client client(server.endpoint());
  v1::EnvConfig config;
  svc::sim::Config local_config;
  for (const auto& [name, value] :
       std::vector<std::pair<std::string, std::string>>{{"height", "24"},
                                                        {"width", "24"},
                                                        {"observation", "memory"},
                                                        {"memory_levels", "2"},
                                                        {"memory_compass", "1"},
                                                        {"collision", "bump"},
                                                        {"max_steps", "90"}}) {
    svc::set_config_field(config, name, value);
    local_config.set(name, value);
  }
  const int copies = 4;
  const svc::Made made = client.make(config, copies, 31, v1::AUTORESET_MODE_SAME_STEP);
  CHECK(made.spec.observation_shape(0) == 6 * 2 + 12);
  CHECK(made.spec.config().memory_compass() == 1);
  svc::sim::VectorEnv local(local_config, copies, 31, svc::sim::Autoreset::kSameStep);
  local.reset();
  REQUIRE(bytes(client.reset(made.handle).observations) == bytes(local.observations()));
  std::uint32_t state = 9;
  for (int t = 0; t < 150; ++t) {
    std::vector<std::uint8_t> actions(copies);
    for (auto& a : actions) {
      state = state * 1664525u + 1013904223u;
      a = static_cast<std::uint8_t>((state >> 8) % 4);
    }
    local.step(actions);
    REQUIRE(bytes(client.step(made.handle, actions).observations) == bytes(local.observations()));
  }

  v1::EnvConfig bad = config;
  bad.set_memory_compass(2);
  try {
    client.make(bad);
    FAIL("accepted memory_compass 2");
  } catch (const svc::ServerError& e) {
    CHECK(e.code() == v1::Error::INVALID_ARGUMENT);
    CHECK(e.field() == "config.memory_compass");
  }
}
