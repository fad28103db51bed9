#include "batch_decode.h"

#include <google/protobuf/io/coded_stream.h>

#include <algorithm>
#include <array>
#include <cstddef>
#include <cstring>
#include <string>
#include <type_traits>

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

namespace {

// One field of a message on the wire: its wire type and content (a varint's value, or a
// length-delimited field's bytes).
struct WireField {
  bool seen = false;
  std::uint32_t wire_type = 0;
  std::uint64_t varint = 0;
  std::string_view bytes;
};

// A base-128 varint from bytes[at...]; false when it does not end in 10 bytes or in `bytes`.
bool read_varint(std::string_view bytes, std::size_t& at, std::uint64_t& value) {
  value = 0;
  for (int shift = 0; shift < 70 && at < bytes.size(); shift += 7) {
    const auto b = static_cast<std::uint8_t>(bytes[at++]);
    value |= std::uint64_t{b & 0x7fu} << shift;
    if (b < 0x80) return true;
  }
  return false;
}

// The fields of `bytes` by number, 1 to N - 1; false for anything but each of them at most
// once with a varint or length-delimited content (a field protobuf would merge, skip or
// refuse is left to protobuf).
template <std::size_t N>
bool scan(std::string_view bytes, std::array<WireField, N>& fields) {
  for (std::size_t at = 0; at < bytes.size();) {
    std::uint64_t key = 0;
    if (!read_varint(bytes, at, key)) return false;
    const std::uint64_t number = key >> 3;
    const auto type = static_cast<std::uint32_t>(key & 7);
    if (number == 0 || number >= N || fields[number].seen) return false;
    WireField& f = fields[number];
    f.seen = true;
    f.wire_type = type;
    if (type == 0) {
      if (!read_varint(bytes, at, f.varint)) return false;
    } else if (type == 2) {
      std::uint64_t length = 0;
      if (!read_varint(bytes, at, length) || length > bytes.size() - at) return false;
      f.bytes = bytes.substr(at, length);
      at += length;
    } else {
      return false;
    }
  }
  return true;
}

bool is_packed(const WireField& f) {
  return f.seen && f.wire_type == 2;
}

// Varints in a packed column (bytes that end one: a loop the compiler vectorizes); false
// when the last one does not end.
bool count_varints(std::string_view bytes, std::size_t& count) {
  count = 0;
  for (const char c : bytes) count += static_cast<std::uint8_t>(c) < 0x80;
  return bytes.empty() || static_cast<std::uint8_t>(bytes.back()) < 0x80;
}

// The varints of a packed column counted by count_varints(), as uint32 (the low 32 bits,
// as protobuf reads a uint32), into the `stride`-spaced slots from `slot`; false for a varint
// longer than protobuf reads (10 bytes).
bool put_varints(std::string_view bytes, unsigned char* slot, std::size_t stride) {
  const auto* p = reinterpret_cast<const std::uint8_t*>(bytes.data());
  const auto* end = p + bytes.size();
  while (p < end) {
    std::uint64_t v = *p++;
    if (v >= 0x80) {
      v &= 0x7f;
      int shift = 7;
      std::uint8_t b;
      do {
        if (shift >= 70) return false;
        b = *p++;
        v |= std::uint64_t{b & 0x7fu} << shift;
        shift += 7;
      } while (b >= 0x80);
    }
    const auto u = static_cast<std::uint32_t>(v);
    std::memcpy(slot, &u, sizeof u);
    slot += stride;
  }
  return true;
}

// Infos' fields by number, and each metric's.
constexpr std::size_t kInfosFields = 16;
struct Metric {
  int number;
  bool is_double;
  std::size_t offset;  // of its member in Info
};
#define SVC_CLIENT_COUNT_METRIC(field, spec_name, type) +1
constexpr int kMetrics = 0 SVC_V1_METRICS(SVC_CLIENT_COUNT_METRIC);
#undef SVC_CLIENT_COUNT_METRIC

const std::array<Metric, kMetrics>& metrics() {
  static const std::array<Metric, kMetrics> table = [] {
    std::array<Metric, kMetrics> t{};
    int i = 0;
#define SVC_CLIENT_METRIC(field, spec_name, type)                                     \
  static_assert(std::is_same_v<type, std::uint32_t> || std::is_same_v<type, double>); \
  t[i++] = Metric{v1::Infos::descriptor()->FindFieldByName(#field)->number(),         \
                  std::is_same_v<type, double>, offsetof(Info, field)};
    SVC_V1_METRICS(SVC_CLIENT_METRIC)
#undef SVC_CLIENT_METRIC
    return t;
  }();
  return table;
}

// Infos of `n` copies checked: every metric there, packed, with n entries.
bool check_infos(std::string_view bytes, std::size_t n, std::array<WireField, kInfosFields>& f) {
  if (!scan(bytes, f)) return false;
  for (const Metric& m : metrics()) {
    if (m.number >= int(kInfosFields) || !is_packed(f[m.number])) return false;
    std::size_t count = 0;
    if (m.is_double) {
      if (f[m.number].bytes.size() != 8 * n) return false;
    } else if (!count_varints(f[m.number].bytes, count) || count != n) {
      return false;
    }
  }
  // No field but the metrics.
  std::size_t seen = 0;
  for (const WireField& w : f) seen += w.seen;
  return seen == metrics().size();
}

bool put_infos(const std::array<WireField, kInfosFields>& f, std::size_t n,
               std::vector<Info>& out) {
  out.resize(n);
  auto* base = reinterpret_cast<unsigned char*>(out.data());
  for (const Metric& m : metrics()) {
    const std::string_view bytes = f[m.number].bytes;
    if (!m.is_double) {
      if (!put_varints(bytes, base + m.offset, sizeof(Info))) return false;
      continue;
    }
    unsigned char* slot = base + m.offset;
    for (std::size_t i = 0; i < n; ++i, slot += sizeof(Info)) {
      std::memcpy(slot, bytes.data() + 8 * i, 8);
    }
  }
  return true;
}

bool is_bool_column(const WireField& f, std::size_t n) {
  return is_packed(f) && f.bytes.size() == n &&
         std::all_of(f.bytes.begin(), f.bytes.end(),
                     [](char c) { return static_cast<std::uint8_t>(c) < 0x80; });
}

void put_bools(std::string_view bytes, std::vector<std::uint8_t>& out) {
  out.resize(bytes.size());
  for (std::size_t i = 0; i < bytes.size(); ++i) out[i] = bytes[i] != 0;
}

// The direct reading; false (with `out` possibly half written) where protobuf must read it.
bool decode_direct(const BatchFields& in, std::string_view observations, Batch& out) {
  std::array<WireField, 10> f;
  if (!scan(in.before, f) || !scan(in.after, f)) return false;
  for (int number : {3, 4, 5, 6, 7, 8, 9}) {
    if (f[number].seen && f[number].wire_type != 2) return false;
  }
  if (f[1].seen && f[1].wire_type != 0) return false;
  const auto n = static_cast<std::size_t>(static_cast<std::uint32_t>(f[1].varint));
  if (n == 0 || observations.size() % n != 0 || f[2].seen) return false;
  const std::size_t obs_size = observations.size() / n;
  if (!is_packed(f[3]) || f[3].bytes.size() != 4 * n || !is_bool_column(f[4], n) ||
      !is_bool_column(f[5], n)) {
    return false;
  }
  std::array<WireField, kInfosFields> infos, final_infos;
  if (!is_packed(f[6]) || !check_infos(f[6].bytes, n, infos)) return false;
  std::size_t k = 0;
  if (!count_varints(f[7].bytes, k)) return false;
  if (f[8].bytes.size() != k * obs_size) return false;
  if (k > 0 ? !check_infos(f[9].bytes, k, final_infos) : !f[9].bytes.empty()) return false;
  std::vector<std::uint32_t> finals(k);
  if (!put_varints(f[7].bytes, reinterpret_cast<unsigned char*>(finals.data()),
                   sizeof(std::uint32_t))) {
    return false;
  }
  if (std::any_of(finals.begin(), finals.end(), [n](std::uint32_t c) { return c >= n; })) {
    return false;
  }

  out.num_copies = static_cast<int>(n);
  out.observation_size = obs_size;
  copy_bytes(observations, out.observations);
  out.rewards.resize(n);
  std::memcpy(out.rewards.data(), f[3].bytes.data(), 4 * n);
  put_bools(f[4].bytes, out.terminated);
  put_bools(f[5].bytes, out.truncated);
  if (!put_infos(infos, n, out.infos)) return false;
  out.final_copies.assign(finals.begin(), finals.end());
  copy_bytes(f[8].bytes, out.final_observations);
  if (k > 0) {
    if (!put_infos(final_infos, k, out.final_infos)) return false;
  } else {
    out.final_infos.clear();
  }
  return true;
}

bool merge(v1::Batch& batch, std::string_view bytes) {
  google::protobuf::io::CodedInputStream input(reinterpret_cast<const std::uint8_t*>(bytes.data()),
                                               static_cast<int>(bytes.size()));
  return batch.MergeFromCodedStream(&input) && input.ConsumedEntireMessage();
}

}  // namespace

void decode_batch(const BatchFields& in, std::string_view observations, Batch& out) {
  if (decode_direct(in, observations, out)) return;
  v1::Batch batch;
  if (!merge(batch, in.before) || !merge(batch, in.after)) {
    throw ProtocolError("malformed reply: the batch is not a protocol v1 Batch");
  }
  decode_batch(batch, observations, out);
}

}  // namespace svc::detail
