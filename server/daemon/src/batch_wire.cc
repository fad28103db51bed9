#include "svc/daemon/batch_wire.h"

#include <algorithm>
#include <bit>
#include <cstring>
#include <string>
#include <type_traits>
#include <vector>

namespace svc::daemon {
namespace {

template <typename T>
using Column = google::protobuf::RepeatedField<T>;

constexpr std::uint32_t kLengthDelimited = 2, kVarint = 0;

constexpr std::size_t varint_size(std::uint64_t v) {
  return static_cast<std::size_t>((std::bit_width(v | 1) + 6) / 7);
}

inline std::uint8_t* put_varint(std::uint64_t v, std::uint8_t* out) {
  while (v >= 0x80) {
    *out++ = static_cast<std::uint8_t>(v | 0x80);
    v >>= 7;
  }
  *out++ = static_cast<std::uint8_t>(v);
  return out;
}

// Field numbers here are all below 16: a tag is one byte.
constexpr std::uint8_t tag(int field, std::uint32_t wire_type) {
  return static_cast<std::uint8_t>(static_cast<std::uint32_t>(field) << 3 | wire_type);
}

// A length-delimited field of `length` bytes: its tag and length, before them.
constexpr std::size_t delimited_size(std::size_t length) {
  return 1 + varint_size(length) + length;
}

inline std::uint8_t* put_header(int field, std::size_t length, std::uint8_t* out) {
  *out++ = tag(field, kLengthDelimited);
  return put_varint(length, out);
}

// A loop the compiler vectorizes: most metrics are below 128, one byte each.
std::size_t varints_size(const Column<std::uint32_t>& c) {
  const std::uint32_t* v = c.data();
  const std::size_t n = static_cast<std::size_t>(c.size());
  std::size_t bytes = n;
  for (std::size_t i = 0; i < n; ++i) {
    bytes += (v[i] >= 1u << 7) + (v[i] >= 1u << 14) + (v[i] >= 1u << 21) + (v[i] >= 1u << 28);
  }
  return bytes;
}

// A packed varint column of `bytes` bytes of contents: omitted when empty, as protobuf does.
std::uint8_t* put_varints(int field, const Column<std::uint32_t>& c, std::size_t bytes,
                          std::uint8_t* out) {
  if (c.empty()) return out;
  out = put_header(field, bytes, out);
  const std::uint32_t* v = c.data();
  const int n = c.size();
  for (int i = 0; i < n; ++i) {
    std::uint32_t x = v[i];
    while (x >= 0x80) {
      *out++ = static_cast<std::uint8_t>(x | 0x80);
      x >>= 7;
    }
    *out++ = static_cast<std::uint8_t>(x);
  }
  return out;
}

// Packed fixed-width columns (float, double, bool) are their bytes, little-endian as in memory.
template <typename T>
std::size_t fixed_size(const Column<T>& c) {
  return c.empty() ? 0 : delimited_size(sizeof(T) * static_cast<std::size_t>(c.size()));
}

template <typename T>
std::uint8_t* put_fixed(int field, const Column<T>& c, std::uint8_t* out) {
  static_assert(std::endian::native == std::endian::little && sizeof(bool) == 1);
  if (c.empty()) return out;
  const std::size_t bytes = sizeof(T) * static_cast<std::size_t>(c.size());
  out = put_header(field, bytes, out);
  std::memcpy(out, c.data(), bytes);
  return out + bytes;
}

// Infos' metrics in field number order, which is the order protobuf writes them in.
struct Metric {
  int number;
  bool is_varint;
  const Column<std::uint32_t>& (*varints)(const v1::Infos&);
  const Column<double>& (*doubles)(const v1::Infos&);
};

template <typename T>
constexpr bool kIsVarint = std::is_same_v<T, std::uint32_t>;

Metric metric_of(int number, const Column<std::uint32_t>& (*get)(const v1::Infos&)) {
  return {number, true, get, nullptr};
}
Metric metric_of(int number, const Column<double>& (*get)(const v1::Infos&)) {
  return {number, false, nullptr, get};
}

const std::vector<Metric>& metrics() {
  static const std::vector<Metric> table = [] {
    const auto* descriptor = v1::Infos::descriptor();
    std::vector<Metric> t;
#define SVC_DAEMON_METRIC(field, spec_name, type)    \
  t.push_back(metric_of(                             \
      descriptor->FindFieldByName(#field)->number(), \
      +[](const v1::Infos& i) -> const Column<type>& { return i.field(); }));
    SVC_V1_METRICS(SVC_DAEMON_METRIC)
#undef SVC_DAEMON_METRIC
    std::sort(t.begin(), t.end(),
              [](const Metric& a, const Metric& b) { return a.number < b.number; });
    return t;
  }();
  return table;
}

std::size_t bytes_field_size(const std::string& bytes) {
  return bytes.empty() ? 0 : delimited_size(bytes.size());
}

std::uint8_t* put_bytes_field(int field, const std::string& bytes, std::uint8_t* out) {
  if (bytes.empty()) return out;
  out = put_header(field, bytes.size(), out);
  std::memcpy(out, bytes.data(), bytes.size());
  return out + bytes.size();
}

// The fields this file writes, so that a new one in svc.proto is not silently left out.
static_assert(v1::Batch::kNumCopiesFieldNumber == 1 && v1::Batch::kObservationsFieldNumber == 2 &&
              v1::Batch::kRewardsFieldNumber == 3 && v1::Batch::kTerminatedFieldNumber == 4 &&
              v1::Batch::kTruncatedFieldNumber == 5 && v1::Batch::kInfosFieldNumber == 6 &&
              v1::Batch::kFinalCopiesFieldNumber == 7 &&
              v1::Batch::kFinalObservationsFieldNumber == 8 &&
              v1::Batch::kFinalInfosFieldNumber == 9);

}  // namespace

std::size_t BatchWriter::size_infos(const v1::Infos& infos, InfosSize& size) {
  size.total = 0;
  const auto& table = metrics();
  for (std::size_t m = 0; m < table.size(); ++m) {
    if (table[m].is_varint) {
      const auto& c = table[m].varints(infos);
      size.columns[m] = varints_size(c);
      size.total += c.empty() ? 0 : delimited_size(size.columns[m]);
    } else {
      size.total += fixed_size(table[m].doubles(infos));
    }
  }
  return size.total;
}

std::uint8_t* BatchWriter::write_infos(const v1::Infos& infos, const InfosSize& size,
                                       std::uint8_t* out) {
  const auto& table = metrics();
  for (std::size_t m = 0; m < table.size(); ++m) {
    out = table[m].is_varint
              ? put_varints(table[m].number, table[m].varints(infos), size.columns[m], out)
              : put_fixed(table[m].number, table[m].doubles(infos), out);
  }
  return out;
}

std::size_t BatchWriter::size(const v1::Batch& b) {
  batch_ = &b;
  total_ = (b.num_copies() != 0 ? 1 + varint_size(b.num_copies()) : 0) + fixed_size(b.rewards()) +
           fixed_size(b.terminated()) + fixed_size(b.truncated()) +
           bytes_field_size(b.final_observations());
  // A submessage is written when present, even empty, as protobuf writes it.
  if (b.has_infos()) total_ += delimited_size(size_infos(b.infos(), infos_));
  if (b.has_final_infos()) total_ += delimited_size(size_infos(b.final_infos(), final_infos_));
  final_copies_ = varints_size(b.final_copies());
  if (!b.final_copies().empty()) total_ += delimited_size(final_copies_);
  return total_;
}

std::uint8_t* BatchWriter::write(std::uint8_t* out) const {
  const v1::Batch& b = *batch_;
  if (b.num_copies() != 0) {
    *out++ = tag(v1::Batch::kNumCopiesFieldNumber, kVarint);
    out = put_varint(b.num_copies(), out);
  }
  out = put_fixed(v1::Batch::kRewardsFieldNumber, b.rewards(), out);
  out = put_fixed(v1::Batch::kTerminatedFieldNumber, b.terminated(), out);
  out = put_fixed(v1::Batch::kTruncatedFieldNumber, b.truncated(), out);
  if (b.has_infos()) {
    out = put_header(v1::Batch::kInfosFieldNumber, infos_.total, out);
    out = write_infos(b.infos(), infos_, out);
  }
  out = put_varints(v1::Batch::kFinalCopiesFieldNumber, b.final_copies(), final_copies_, out);
  out = put_bytes_field(v1::Batch::kFinalObservationsFieldNumber, b.final_observations(), out);
  if (b.has_final_infos()) {
    out = put_header(v1::Batch::kFinalInfosFieldNumber, final_infos_.total, out);
    out = write_infos(b.final_infos(), final_infos_, out);
  }
  return out;
}

SizeBounds step_fields_bounds(std::size_t n, bool same_step) {
  std::size_t fixed = 1 + varint_size(n) + delimited_size(4 * n) + 2 * delimited_size(n);
  std::size_t infos_low = 0, infos_high = 0;
#define SVC_DAEMON_BOUND_METRIC(field, spec_name, type) \
  if constexpr (kIsVarint<type>) {                      \
    infos_low += delimited_size(n);                     \
    infos_high += delimited_size(5 * n);                \
  } else {                                              \
    infos_low += delimited_size(sizeof(type) * n);      \
    infos_high += delimited_size(sizeof(type) * n);     \
  }
  SVC_V1_METRICS(SVC_DAEMON_BOUND_METRIC)
#undef SVC_DAEMON_BOUND_METRIC
  // Same-step mode always carries final_infos, empty when no episode ended.
  if (same_step) fixed += 2;
  return {fixed + delimited_size(infos_low), fixed + delimited_size(infos_high)};
}

}  // namespace svc::daemon
