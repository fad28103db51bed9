#include "svc/daemon/reply.h"

#include <google/protobuf/io/coded_stream.h>
#include <google/protobuf/wire_format_lite.h>

#include <cstring>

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

}  // namespace

void Reply::clear() {
  response_.Clear();
  batch_payload_ = v1::Response::PAYLOAD_NOT_SET;
  handle_.reset();
  observations_ = {};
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

std::size_t Reply::size() {
  shell_size_ = response_.ByteSizeLong();
  if (batch_payload_ == v1::Response::PAYLOAD_NOT_SET) return total_size_ = shell_size_;
  const std::size_t obs = observations_.size();
  batch_size_ = batch_.ByteSizeLong() + header_size(kObservationsField, obs) + obs;
  const google::protobuf::MessageLite& payload =
      batch_payload_ == v1::Response::kStep
          ? static_cast<const google::protobuf::MessageLite&>(step_)
          : reset_;
  payload_size_ = payload.ByteSizeLong() + header_size(kBatchField, batch_size_) + batch_size_;
  return total_size_ = shell_size_ + header_size(batch_payload_, payload_size_) + payload_size_;
}

void Reply::write(std::uint8_t* out) const {
  // Fields may come in any order on the wire: the observations go first, so that they are
  // written straight after their header, then the rest of the batch.
  out = response_.SerializeWithCachedSizesToArray(out);
  if (batch_payload_ == v1::Response::PAYLOAD_NOT_SET) return;
  out = write_header(batch_payload_, payload_size_, out);
  out = batch_payload_ == v1::Response::kStep ? step_.SerializeWithCachedSizesToArray(out)
                                              : reset_.SerializeWithCachedSizesToArray(out);
  out = write_header(kBatchField, batch_size_, out);
  out = write_header(kObservationsField, observations_.size(), out);
  if (!observations_.empty()) std::memcpy(out, observations_.data(), observations_.size());
  out += observations_.size();
  batch_.SerializeWithCachedSizesToArray(out);
}

std::string Reply::serialize() {
  std::string bytes(size(), '\0');
  write(reinterpret_cast<std::uint8_t*>(bytes.data()));
  return bytes;
}

}  // namespace svc::daemon
