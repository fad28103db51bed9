#include "svc/daemon/reply.h"

#include <google/protobuf/io/coded_stream.h>
#include <google/protobuf/wire_format_lite.h>

#include <cstring>
#include <new>

#include "svc/daemon/handle_table.h"

namespace svc::daemon {
namespace {

using google::protobuf::io::CodedOutputStream;
using WireFormatLite = google::protobuf::internal::WireFormatLite;

// A length-delimited field's tag and length, before its `length` bytes.
std::size_t header_size(int field, std::size_t length) {
  return CodedOutputStream::VarintSize32(
             WireFormatLite::MakeTag(field, WireFormatLite::WIRETYPE_LENGTH_DELIMITED)) +
         CodedOutputStream::VarintSize64(length);
}

std::uint8_t* write_header(int field, std::size_t length, std::uint8_t* out) {
  out = CodedOutputStream::WriteVarint32ToArray(
      WireFormatLite::MakeTag(field, WireFormatLite::WIRETYPE_LENGTH_DELIMITED), out);
  return CodedOutputStream::WriteVarint64ToArray(length, out);
}

// Response.reset and Response.step wrap their batch alike: field 1 of the payload.
static_assert(int{v1::ResetResponse::kBatchFieldNumber} ==
              int{v1::StepResponse::kBatchFieldNumber});
constexpr int kBatchField = v1::StepResponse::kBatchFieldNumber;
constexpr int kObservationsField = v1::Batch::kObservationsFieldNumber;

Reply::Bytes allocate(std::size_t size) {
  Reply::Bytes bytes;
  bytes.data.reset(static_cast<std::uint8_t*>(std::malloc(size == 0 ? 1 : size)));
  if (!bytes.data) throw std::bad_alloc();
  bytes.size = size;
  return bytes;
}

}  // namespace

void Reply::clear() {
  response_.Clear();
  batch_payload_ = v1::Response::PAYLOAD_NOT_SET;
  handle_.reset();
  observations_ = {};
  placed_.data.reset();
  placed_capacity_ = placed_at_ = 0;
}

v1::Batch* Reply::start_batch(v1::Response::PayloadCase payload) {
  batch_payload_ = payload;
  step_.Clear();
  reset_.Clear();
  return &batch_;
}

void Reply::set_observations(std::shared_ptr<const Handle> handle,
                             std::span<const std::uint8_t> observations) {
  handle_ = std::move(handle);
  observations_ = observations;
}

std::size_t Reply::prefix_size(std::size_t observations, std::size_t fields) const {
  const std::size_t batch = header_size(kObservationsField, observations) + observations + fields;
  const std::size_t other = payload().ByteSizeLong();
  const std::size_t payload_size = other + header_size(kBatchField, batch) + batch;
  return response_.ByteSizeLong() + header_size(batch_payload_, payload_size) + other +
         header_size(kBatchField, batch) + header_size(kObservationsField, observations);
}

const google::protobuf::MessageLite& Reply::payload() const {
  if (batch_payload_ == v1::Response::kStep) return step_;
  return reset_;
}

std::uint8_t* Reply::place_observations(std::size_t bytes, SizeBounds fields) {
  placed_.data.reset();
  // Below this, copying the observations costs less than a buffer ZeroMQ takes over (an
  // allocation of its own besides).
  constexpr std::size_t kPlacedFrom = 16 << 10;
  if (bytes < kPlacedFrom) return nullptr;
  const std::size_t low = prefix_size(bytes, fields.low), high = prefix_size(bytes, fields.high);
  if (low != high) return nullptr;
  placed_capacity_ = high + bytes + fields.high;
  placed_at_ = high;
  placed_ = allocate(placed_capacity_);
  return placed_.data.get() + placed_at_;
}

std::size_t Reply::size() {
  shell_size_ = response_.ByteSizeLong();
  if (batch_payload_ == v1::Response::PAYLOAD_NOT_SET) return total_size_ = shell_size_;
  const std::size_t obs = observations_.size();
  fields_size_ = writer_.size(batch_);
  batch_size_ = header_size(kObservationsField, obs) + obs + fields_size_;
  payload_size_ = payload().ByteSizeLong() + header_size(kBatchField, batch_size_) + batch_size_;
  return total_size_ = shell_size_ + header_size(batch_payload_, payload_size_) + payload_size_;
}

void Reply::write(std::uint8_t* out, bool observations_in_place) const {
  // Fields may come in any order on the wire: the observations go first, so that they are
  // written straight after their header, then the rest of the batch.
  out = response_.SerializeWithCachedSizesToArray(out);
  if (batch_payload_ == v1::Response::PAYLOAD_NOT_SET) return;
  out = write_header(batch_payload_, payload_size_, out);
  out = payload().SerializeWithCachedSizesToArray(out);
  out = write_header(kBatchField, batch_size_, out);
  out = write_header(kObservationsField, observations_.size(), out);
  if (!observations_.empty() && !observations_in_place) {
    std::memcpy(out, observations_.data(), observations_.size());
  }
  out += observations_.size();
  writer_.write(out);
}

Reply::Bytes Reply::take() {
  const std::size_t total = size();
  Bytes bytes;
  bytes.size = total;
  if (placed_.data && total <= placed_capacity_ &&
      total - fields_size_ - observations_.size() == placed_at_) {
    write(placed_.data.get(), /*observations_in_place=*/true);
    bytes.data = std::move(placed_.data);
  }
  placed_.data.reset();
  return bytes;
}

std::string Reply::serialize() {
  const Bytes bytes = take();
  if (bytes.data) return std::string(reinterpret_cast<const char*>(bytes.data.get()), bytes.size);
  std::string out(bytes.size, '\0');
  write(reinterpret_cast<std::uint8_t*>(out.data()));
  return out;
}

}  // namespace svc::daemon
