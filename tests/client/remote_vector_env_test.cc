// svc::RemoteVectorEnv: copies spread over several servers behave as one in-process VectorEnv.
#include "svc/client/remote_vector_env.h"

#include <catch2/catch.hpp>
#include <string>
#include <vector>

#include "bytes.h"
#include "server_process.h"
#include "svc/sim/vector_env.h"

namespace {

namespace v1 = svc::v1;
using svc::testing::bytes;
using svc::testing::ServerProcess;

}  // namespace

TEST_CASE("copies spread over two servers give the bytes of one in-process VectorEnv") {
  ServerProcess s1(SVC_SERVER_BINARY), s2(SVC_SERVER_BINARY);
  svc::Client c1(s1.endpoint()), c2(s2.endpoint());
  v1::EnvConfig config;
  config.set_height(12);
  config.set_width(16);
  config.set_max_steps(30);
  const int copies = 9;
  svc::RemoteVectorEnv remote({&c1, &c2}, config, copies, 500, v1::AUTORESET_MODE_SAME_STEP);
  CHECK(remote.num_copies() == copies);
  CHECK(remote.spec().num_copies() == std::uint32_t(copies));
  CHECK(remote.observation_size() == 4 * 11 * 11);

  svc::sim::Config sim_config;
  sim_config.height = 12;
  sim_config.width = 16;
  sim_config.max_steps = 30;
  svc::sim::VectorEnv local(sim_config, copies, 500, svc::sim::Autoreset::kSameStep);
  local.reset();
  REQUIRE(bytes(remote.reset().observations) == bytes(local.observations()));
  std::uint32_t state = 3;
  for (int t = 0; t < 80; ++t) {
    std::vector<std::uint8_t> actions(copies);
    for (auto& a : actions) a = std::uint8_t(((state = state * 1664525u + 1013904223u) >> 16) % 5);
    local.step(actions);
    const svc::Batch& b = remote.step(actions);
    REQUIRE(b.num_copies == copies);
    REQUIRE(bytes(b.observations) == bytes(local.observations()));
    REQUIRE(b.rewards == std::vector<float>(local.rewards().begin(), local.rewards().end()));
    REQUIRE(b.final_copies == local.final_copies());
    for (int i = 0; i < copies; ++i) REQUIRE(b.infos[i].steps == local.infos()[i].steps);
  }
  const svc::Rendered r = remote.render(8);  // held by the second server
  CHECK(r.data.substr(1, 3) == "PNG");
  CHECK_THROWS_AS(remote.render(9), std::out_of_range);
  CHECK_THROWS_AS(remote.step(std::vector<std::uint8_t>(3)), std::invalid_argument);
  remote.close();
  CHECK_THROWS_AS(remote.step(std::vector<std::uint8_t>(copies)), std::logic_error);
}

TEST_CASE("a server error in one part leaves every client ready for the next step") {
  ServerProcess s1(SVC_SERVER_BINARY), s2(SVC_SERVER_BINARY);
  svc::Client c1(s1.endpoint()), c2(s2.endpoint());
  v1::EnvConfig config;
  config.set_height(10);
  config.set_width(10);
  svc::RemoteVectorEnv remote({&c1, &c2}, config, 4, 1);
  remote.reset();
  CHECK_THROWS_AS(remote.step(std::vector<std::uint8_t>{0, 0, 0, 7}), svc::ServerError);
  CHECK(remote.step(std::vector<std::uint8_t>{0, 0, 0, 0}).infos[3].steps == 1);
}
