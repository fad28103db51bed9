// The client's reading of a batch straight from the wire against protobuf's parser and the
// decoding of its Batch message: the same svc::Batch, or the same failure, for batches as
// svc-server writes them and for every departure from that (fields repeated, unpacked,
// unknown, missing, of the wrong size, out of range).
#include "batch_decode.h"

#include <catch2/catch.hpp>
#include <optional>
#include <random>
#include <string>
#include <vector>

namespace {

namespace v1 = svc::v1;

// What a reading gave: the Batch, or the failure's message.
struct Result {
  std::optional<svc::Batch> batch;
  std::string error;
};

template <typename Decode>
Result run(Decode decode) {
  Result r;
  try {
    svc::Batch b;
    b.rewards = {9, 9, 9};  // a reused Batch's leftovers must not matter
    decode(b);
    r.batch = b;
  } catch (const svc::ProtocolError& e) {
    r.error = e.what();
  }
  return r;
}

void check_same(const Result& direct, const Result& reference) {
  REQUIRE(direct.batch.has_value() == reference.batch.has_value());
  if (!reference.batch) return;
  const svc::Batch &a = *direct.batch, &b = *reference.batch;
  CHECK(a.num_copies == b.num_copies);
  CHECK(a.observation_size == b.observation_size);
  CHECK(a.observations == b.observations);
  CHECK(a.rewards == b.rewards);
  CHECK(a.terminated == b.terminated);
  CHECK(a.truncated == b.truncated);
  CHECK(a.final_copies == b.final_copies);
  CHECK(a.final_observations == b.final_observations);
  REQUIRE(a.infos.size() == b.infos.size());
  REQUIRE(a.final_infos.size() == b.final_infos.size());
  for (const std::string& name : svc::metric_names()) {
    for (std::size_t i = 0; i < a.infos.size(); ++i) {
      CHECK(svc::metric(a.infos[i], name) == svc::metric(b.infos[i], name));
    }
    for (std::size_t i = 0; i < a.final_infos.size(); ++i) {
      CHECK(svc::metric(a.final_infos[i], name) == svc::metric(b.final_infos[i], name));
    }
  }
}

void fill_infos(v1::Infos* infos, int n, std::mt19937& rng) {
  for (int i = 0; i < n; ++i) {
#define SVC_TEST_FILL(field, spec_name, type)                               \
  if constexpr (std::is_same_v<type, std::uint32_t>) {                      \
    infos->add_##field(rng() % 3 ? rng() % 300 : rng());                    \
  } else {                                                                  \
    infos->add_##field(std::uniform_real_distribution<double>(-5, 5)(rng)); \
  }
    SVC_V1_METRICS(SVC_TEST_FILL)
#undef SVC_TEST_FILL
  }
}

// A batch as svc-server writes one, of n copies, k of them ended in same-step mode.
v1::Batch server_batch(int n, int k, std::size_t obs, std::mt19937& rng) {
  v1::Batch b;
  b.set_num_copies(n);
  for (int i = 0; i < n; ++i) {
    b.add_rewards(std::uniform_real_distribution<float>(-1, 1)(rng));
    b.add_terminated(rng() % 3 == 0);
    b.add_truncated(rng() % 7 == 0);
  }
  fill_infos(b.mutable_infos(), n, rng);
  for (int j = 0; j < k; ++j) b.add_final_copies(rng() % n);
  b.set_final_observations(std::string(std::size_t(k) * obs, char(rng())));
  if (k > 0 || rng() % 2) fill_infos(b.mutable_final_infos(), k, rng);
  return b;
}

std::string varint(std::uint64_t v) {
  std::string s;
  for (; v >= 0x80; v >>= 7) s += char(v | 0x80);
  return s + char(v);
}

}  // namespace

TEST_CASE("a batch read straight from the wire is what protobuf and decode_batch make of it") {
  std::mt19937 rng(11);
  for (int round = 0; round < 400; ++round) {
    const int n = 1 + int(rng() % 40);
    const std::size_t obs = 1 + rng() % 9;
    const int k = rng() % 3 ? 0 : int(rng() % 4);
    v1::Batch b = server_batch(n, k, obs, rng);
    std::string observations(std::size_t(n) * obs, 'o');
    // Departures from what the server writes, one at a time or none.
    std::string extra;
    switch (rng() % 16) {
      case 0:
        b.add_rewards(1);  // a column one too long
        break;
      case 1:
        b.mutable_infos()->mutable_steps()->RemoveLast();
        break;
      case 2:
        b.clear_infos();
        break;
      case 3:
        b.set_num_copies(0);
        break;
      case 4:
        if (k > 0) b.set_final_copies(0, n);  // out of range
        break;
      case 5:
        extra = varint(4 << 3) + varint(1);  // an unpacked bool: protobuf appends it
        break;
      case 6:
        extra = varint(12 << 3) + varint(5);  // an unknown field
        break;
      case 7:
        extra = varint(1 << 3) + varint(n);  // num_copies twice
        break;
      case 8:
        extra = varint(3 << 3 | 2) + varint(4) + std::string(4, '\0');  // rewards again
        break;
      case 9:
        observations.pop_back();  // not n observations
        break;
      case 10:
        extra = varint(4 << 3 | 2) + varint(std::uint64_t(n)) + std::string(std::size_t(n), '\2');
        break;
      case 11:
        extra = std::string("\x08\xff", 2);  // a varint cut short
        break;
      case 12:
        b.set_num_copies(std::uint32_t(n) + (1u << 31));  // not n, as 32 bits
        break;
      default:
        break;
    }
    const std::string wire = b.SerializeAsString() + extra;
    // The server writes everything after the observations; split elsewhere too.
    const std::size_t cut = rng() % 2 ? 0 : b.ByteSizeLong();
    const svc::detail::BatchFields fields{true, std::string_view(wire).substr(0, cut),
                                          std::string_view(wire).substr(cut)};
    INFO("round " << round);
    const Result direct =
        run([&](svc::Batch& out) { svc::detail::decode_batch(fields, observations, out); });
    const Result reference = run([&](svc::Batch& out) {
      v1::Batch parsed;
      if (!parsed.ParseFromString(wire)) throw svc::ProtocolError("unparsable");
      svc::detail::decode_batch(parsed, observations, out);
    });
    check_same(direct, reference);
  }
}
