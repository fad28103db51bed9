#include "batch_decode.h"

#include <algorithm>
#include <cstring>
#include <string>

namespace svc::detail {
namespace {

// resize + memcpy: assigning char iterators to a vector<uint8_t> would go byte by byte.
void copy_bytes(std::string_view in, std::vector<std::uint8_t>& out) {
  out.resize(in.size());
  if (!in.empty()) std::memcpy(out.data(), in.data(), in.size());
}

template <typename Column>
void expect_size(const Column& column, std::size_t n, const char* name) {
  if (static_cast<std::size_t>(column.size()) != n) {
    throw ProtocolError(std::string("malformed reply: ") + name + " has " +
                        std::to_string(column.size()) + " entries for " + std::to_string(n) +
                        " copies");
  }
}

void decode_infos(const v1::Infos& in, std::size_t n, std::vector<Info>& out) {
#define SVC_CLIENT_EXPECT_METRIC(field, spec_name, type) \
  expect_size(in.field(), n, "infos." #field);
  SVC_V1_METRICS(SVC_CLIENT_EXPECT_METRIC)
#undef SVC_CLIENT_EXPECT_METRIC
  out.resize(n);
#define SVC_CLIENT_COPY_METRIC(field, spec_name, type) \
  for (std::size_t i = 0; i < n; ++i) out[i].field = in.field(static_cast<int>(i));
  SVC_V1_METRICS(SVC_CLIENT_COPY_METRIC)
#undef SVC_CLIENT_COPY_METRIC
}

}  // namespace

void decode_batch(const v1::Batch& in, std::string_view observations, Batch& out) {
  const std::size_t n = in.num_copies();
  out.num_copies = static_cast<int>(n);
  if (n == 0 || observations.size() % n != 0) {
    throw ProtocolError("malformed reply: " + std::to_string(observations.size()) +
                        " observation bytes for " + std::to_string(n) + " copies");
  }
  out.observation_size = observations.size() / n;
  copy_bytes(observations, out.observations);
  expect_size(in.rewards(), n, "rewards");
  expect_size(in.terminated(), n, "terminated");
  expect_size(in.truncated(), n, "truncated");
  out.rewards.resize(n);
  std::memcpy(out.rewards.data(), in.rewards().data(), n * sizeof(float));
  out.terminated.assign(in.terminated().begin(), in.terminated().end());
  out.truncated.assign(in.truncated().begin(), in.truncated().end());
  decode_infos(in.infos(), n, out.infos);

  const std::size_t k = static_cast<std::size_t>(in.final_copies_size());
  out.final_copies.assign(in.final_copies().begin(), in.final_copies().end());
  if (std::any_of(out.final_copies.begin(), out.final_copies.end(),
                  [n](int c) { return c < 0 || static_cast<std::size_t>(c) >= n; }) ||
      in.final_observations().size() != k * out.observation_size) {
    throw ProtocolError("malformed reply: final observations do not match final_copies");
  }
  copy_bytes(in.final_observations(), out.final_observations);
  if (k > 0) {
    decode_infos(in.final_infos(), k, out.final_infos);
  } else {
    out.final_infos.clear();
  }
}

}  // namespace svc::detail
