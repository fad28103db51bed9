// The server's own Batch writer against protobuf's: the same bytes for any Batch, and step
// and reset replies byte for byte what protobuf's serializer made of them before the writer
// (the observations first, then the batch's other fields in protobuf's order).
#include "svc/daemon/batch_wire.h"

#include <catch2/catch.hpp>
#include <cstdint>
#include <limits>
#include <random>
#include <span>
#include <string>
#include <vector>

#include "svc/daemon/batch_encoder.h"
#include "svc/daemon/env_config.h"
#include "svc/daemon/server_core.h"
#include "svc/sim/vector_env.h"

namespace {

namespace v1 = svc::v1;

// Values where a varint gains a byte, and the extremes.
std::uint32_t edgy(std::mt19937& rng) {
  static const std::uint32_t kEdges[] = {
      0, 1, 127, 128, 16383, 16384, 2097151, 2097152, 268435455, 268435456, 0x7fffffff, 0xffffffff};
  if (rng() % 2) return kEdges[rng() % std::size(kEdges)];
  return rng() >> (rng() % 32);
}

void fill_infos(v1::Infos* infos, int n, std::mt19937& rng) {
  std::uniform_real_distribution<double> real(-1e6, 1e6);
  for (int i = 0; i < n; ++i) {
#define SVC_TEST_FILL(field, spec_name, type)          \
  if constexpr (std::is_same_v<type, std::uint32_t>) { \
    infos->add_##field(edgy(rng));                     \
  } else {                                             \
    infos->add_##field(real(rng));                     \
  }
    SVC_V1_METRICS(SVC_TEST_FILL)
#undef SVC_TEST_FILL
  }
}

std::string fields_of(const v1::Batch& batch) {
  svc::daemon::BatchWriter writer;
  std::string bytes(writer.size(batch), '\0');
  auto* end = writer.write(reinterpret_cast<std::uint8_t*>(bytes.data()));
  REQUIRE(end == reinterpret_cast<std::uint8_t*>(bytes.data()) + bytes.size());
  return bytes;
}

// A reply as the server wrote it with protobuf's serializer: Response.request_id, the
// payload's header, the batch's header, the observations, then protobuf's bytes of the rest.
std::string reference_reply(std::uint64_t request_id, int payload_field, const v1::Batch& rest,
                            const std::string& observations) {
  const auto header = [](int field, std::size_t length) {
    std::string h;
    for (std::uint64_t v : {std::uint64_t(field) << 3 | 2, std::uint64_t(length)}) {
      for (; v >= 0x80; v >>= 7) h += char(v | 0x80);
      h += char(v);
    }
    return h;
  };
  const std::string tail = rest.SerializeAsString();
  const std::string batch = header(2, observations.size()) + observations + tail;
  const std::string payload = header(1, batch.size()) + batch;
  v1::Response shell;
  shell.set_request_id(request_id);
  return shell.SerializeAsString() + header(payload_field, payload.size()) + payload;
}

}  // namespace

TEST_CASE("the Batch writer gives protobuf's bytes for any Batch, empty columns included") {
  std::mt19937 rng(7);
  for (int round = 0; round < 300; ++round) {
    const int n = round < 5 ? round : int(rng() % 300);
    v1::Batch b;
    if (rng() % 4) b.set_num_copies(rng() % 3 ? std::uint32_t(n) : edgy(rng));
    for (int i = 0; i < n; ++i) {
      b.add_rewards(std::uniform_real_distribution<float>(-2, 2)(rng));
      b.add_terminated(rng() % 2);
      b.add_truncated(rng() % 5 == 0);
    }
    if (rng() % 5) fill_infos(b.mutable_infos(), rng() % 6 ? n : 0, rng);
    if (rng() % 3 == 0) {
      const int k = int(rng() % 4);
      for (int j = 0; j < k; ++j) b.add_final_copies(edgy(rng));
      b.set_final_observations(std::string(std::size_t(k) * (rng() % 500), char(rng())));
      fill_infos(b.mutable_final_infos(), k, rng);
    }
    INFO("round " << round << ", " << n << " copies");
    REQUIRE(fields_of(b) == b.SerializeAsString());
  }
}

TEST_CASE("step and reset replies are byte for byte what protobuf's serializer made of them") {
  const auto mode = GENERATE(v1::AUTORESET_MODE_NEXT_STEP, v1::AUTORESET_MODE_SAME_STEP,
                             v1::AUTORESET_MODE_DISABLED);
  const int copies = GENERATE(1, 7, 300);
  const int threads = GENERATE(1, 2);
  svc::daemon::ServerCore core({}, threads, nullptr);
  v1::EnvConfig config;
  config.set_height(12);
  config.set_width(12);
  config.set_max_steps(9);  // episodes end every few steps: finals, resets and refusals
  std::uint64_t id = 0;
  const auto call = [&](v1::Request r) {
    r.set_request_id(++id);
    return core.handle("client", r.SerializeAsString());
  };
  v1::Request make;
  *make.mutable_make()->mutable_config() = config;
  make.mutable_make()->set_num_copies(copies);
  make.mutable_make()->set_seed(5);
  make.mutable_make()->set_autoreset(mode);
  v1::Response made;
  REQUIRE(made.ParseFromString(call(make)));
  REQUIRE(made.has_make());

  svc::sim::VectorEnv local(svc::daemon::to_sim_config(config), copies, 5,
                            svc::daemon::to_sim_autoreset(mode));
  const auto expected_now = [&](int payload_field) {
    v1::Batch rest;
    svc::daemon::encode_batch(local, &rest, /*observations=*/false);
    const auto obs = local.observations();
    return reference_reply(id, payload_field, rest, std::string(obs.begin(), obs.end()));
  };
  v1::Request reset;
  reset.mutable_reset()->set_handle(made.make().handle());
  const std::string reset_bytes = call(reset);
  local.reset();
  REQUIRE(reset_bytes == expected_now(v1::Response::kResetFieldNumber));

  std::mt19937 rng(copies);
  for (int t = 0; t < 30; ++t) {
    std::string actions(std::size_t(copies), '\0');
    for (auto& a : actions) a = char(rng() % 5);  // STOP too: episodes end early
    v1::Request step;
    step.mutable_step()->set_handle(made.make().handle());
    step.mutable_step()->set_actions(actions);
    const std::string bytes = call(step);
    const std::span<const std::uint8_t> a(reinterpret_cast<const std::uint8_t*>(actions.data()),
                                          actions.size());
    bool refused = false;
    try {
      local.check_actions(a);
      local.step(a);
    } catch (const std::exception&) {
      refused = true;  // autoreset disabled: an ended copy stepped
    }
    v1::Response r;
    REQUIRE(r.ParseFromString(bytes));
    INFO("step " << t);
    REQUIRE(r.has_error() == refused);
    if (refused) {
      const std::string again = call(reset);
      local.reset();
      REQUIRE(again == expected_now(v1::Response::kResetFieldNumber));
      continue;
    }
    REQUIRE(bytes == expected_now(v1::Response::kStepFieldNumber));
  }
}
