// Per-copy reset seeds through the C++ client: Client::reset_with_seeds on one handle and
// RemoteVectorEnv::reset_with_seeds across two servers, against fresh one-copy handles.
#include <catch2/catch.hpp>
#include <cstdint>
#include <string>
#include <vector>

#include "bytes.h"
#include "server_process.h"
#include "svc/client/client.h"
#include "svc/client/remote_vector_env.h"

namespace {

namespace v1 = svc::v1;
using svc::testing::bytes;
using svc::testing::ServerProcess;

v1::EnvConfig small_config() {
  v1::EnvConfig c;
  c.set_height(12);
  c.set_width(14);
  c.set_max_steps(40);
  return c;
}

// The first view and the whole map (raw RGB render) of a one-copy handle reset with `seed`.
std::pair<std::string, std::string> alone(svc::Client& client, std::uint64_t seed) {
  const std::uint64_t h = client.make(small_config(), 1, seed + 1).handle;
  const svc::Batch b = client.reset(h, seed);
  const std::string picture = client.render(h, 0, v1::RENDER_FORMAT_RGB).data;
  client.close(h);
  return {bytes(b.observation(0)), picture};
}

}  // namespace

TEST_CASE("Client::reset_with_seeds gives each copy the map of its own seed") {
  ServerProcess server(SVC_SERVER_BINARY);
  svc::Client client(server.endpoint());
  const std::uint64_t h = client.make(small_config(), 3, 40).handle;
  const std::vector<std::uint64_t> seeds = {11, 5, std::uint64_t{1} << 40};
  const svc::Batch all = client.reset_with_seeds(h, seeds);
  REQUIRE(all.num_copies == 3);
  for (int i = 0; i < 3; ++i) {
    CAPTURE(i);
    const auto [view, picture] = alone(client, seeds[i]);
    CHECK(bytes(all.observation(i)) == view);
    CHECK(client.render(h, i, v1::RENDER_FORMAT_RGB).data == picture);
  }
  // One seed per entry of `copies`; the others keep their episodes.
  const std::string copy0 = client.render(h, 0, v1::RENDER_FORMAT_RGB).data;
  const std::vector<std::uint64_t> one = {99};
  const std::vector<int> copies = {2};
  const svc::Batch some = client.reset_with_seeds(h, one, copies);
  CHECK(bytes(some.observation(2)) == alone(client, 99).first);
  CHECK(client.render(h, 0, v1::RENDER_FORMAT_RGB).data == copy0);

  try {
    client.reset_with_seeds(h, one);  // one seed for three copies
    FAIL("no ServerError");
  } catch (const svc::ServerError& e) {
    CHECK(e.code() == v1::Error::INVALID_ARGUMENT);
    CHECK(e.field() == "seeds");
  }
  CHECK(client.reset(h).num_copies == 3);  // and the client goes on
}

TEST_CASE("RemoteVectorEnv::reset_with_seeds gives copy i seeds[i] whichever server holds it") {
  ServerProcess s1(SVC_SERVER_BINARY), s2(SVC_SERVER_BINARY);
  svc::Client c1(s1.endpoint()), c2(s2.endpoint());
  svc::RemoteVectorEnv remote({&c1, &c2}, small_config(), 5, 300);
  const std::vector<std::uint64_t> seeds = {8, 1, 8, 70000, 3};
  const svc::Batch& b = remote.reset_with_seeds(seeds);
  REQUIRE(b.num_copies == 5);
  for (int i = 0; i < 5; ++i) {
    CAPTURE(i);
    CHECK(bytes(b.observation(i)) == alone(c1, seeds[i]).first);
  }
  CHECK(bytes(b.observation(0)) == bytes(b.observation(2)));  // the same seed, the same map
  CHECK_THROWS_AS(remote.reset_with_seeds(std::vector<std::uint64_t>(4, 1)), std::invalid_argument);
}
