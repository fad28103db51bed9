// A Batch's fields but its observations, in exactly the bytes protobuf's serializer writes
// for them (field order, packed columns, presence), written by a loop per column instead of
// protobuf's generic size and write passes: a step reply of 256 copies has 2,800 numbers
// besides its observations, and sizing and writing them through protobuf cost the server
// about a third of what stepping the copies' worlds does. tests/server/daemon/batch_wire_test.cc
// holds it to protobuf's bytes.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>

#include "svc/v1/svc.pb.h"
#include "svc/v1/vocabulary.h"

namespace svc::daemon {

class BatchWriter {
 public:
  // Bytes of every field of `batch` but `observations`, as protobuf would write them; the
  // sizes found are kept for write(). `batch` must not change in between.
  std::size_t size(const v1::Batch& batch);
  // Writes them (size() bytes) and returns the end.
  std::uint8_t* write(std::uint8_t* out) const;

 private:
#define SVC_DAEMON_COUNT_METRIC(field, spec_name, type) +1
  static constexpr int kMetrics = 0 SVC_V1_METRICS(SVC_DAEMON_COUNT_METRIC);
#undef SVC_DAEMON_COUNT_METRIC
  // An Infos message's size and its columns' contents' sizes, in field number order.
  struct InfosSize {
    std::array<std::size_t, kMetrics> columns{};
    std::size_t total = 0;
  };
  static std::size_t size_infos(const v1::Infos& infos, InfosSize& size);
  static std::uint8_t* write_infos(const v1::Infos& infos, const InfosSize& size,
                                   std::uint8_t* out);

  const v1::Batch* batch_ = nullptr;
  InfosSize infos_, final_infos_;
  std::size_t final_copies_ = 0, total_ = 0;
};

// Bounds on BatchWriter::size() of a step reply of `copies` copies before the copies are
// stepped, when no episode ends in same-step mode: the metrics' varints take 1 to 5 bytes.
struct SizeBounds {
  std::size_t low, high;
};
SizeBounds step_fields_bounds(std::size_t copies, bool same_step);

}  // namespace svc::daemon
