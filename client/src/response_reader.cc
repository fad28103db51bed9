#include "response_reader.h"

#include <google/protobuf/io/coded_stream.h>
#include <google/protobuf/wire_format_lite.h>

#include <climits>

namespace svc::detail {
namespace {

using google::protobuf::io::CodedInputStream;
using WireFormatLite = google::protobuf::internal::WireFormatLite;

struct Span {
  std::size_t begin = 0, end = 0;
};

// Where the one length-delimited field `number` is among the fields of bytes[range]: the
// whole field and its content. False when it is not there exactly once, when the bytes are
// malformed, or when `only` is set and another field than it and `allowed` is present.
bool locate(std::string_view bytes, Span range, int number, Span& field, Span& content,
            bool only = false, int allowed = 0) {
  CodedInputStream input(reinterpret_cast<const std::uint8_t*>(bytes.data()) + range.begin,
                         static_cast<int>(range.end - range.begin));
  int found = 0;
  for (;;) {
    const std::size_t at = range.begin + static_cast<std::size_t>(input.CurrentPosition());
    const std::uint32_t tag = input.ReadTag();
    if (tag == 0) break;
    const int n = static_cast<int>(WireFormatLite::GetTagFieldNumber(tag));
    if (n == number &&
        WireFormatLite::GetTagWireType(tag) == WireFormatLite::WIRETYPE_LENGTH_DELIMITED) {
      std::uint32_t length = 0;
      if (!input.ReadVarint32(&length)) return false;
      const std::size_t begin = range.begin + static_cast<std::size_t>(input.CurrentPosition());
      if (!input.Skip(static_cast<int>(length))) return false;
      field = {at, begin + length};
      content = {begin, begin + length};
      ++found;
      continue;
    }
    if (only && n != allowed) return false;
    if (!WireFormatLite::SkipField(&input, tag)) return false;
  }
  return found == 1 && input.ConsumedEntireMessage() &&
         range.begin + static_cast<std::size_t>(input.CurrentPosition()) == range.end;
}

bool merge(google::protobuf::MessageLite& message, std::string_view bytes, Span part) {
  if (part.begin == part.end) return true;
  CodedInputStream input(reinterpret_cast<const std::uint8_t*>(bytes.data()) + part.begin,
                         static_cast<int>(part.end - part.begin));
  return message.MergePartialFromCodedStream(&input) && input.ConsumedEntireMessage();
}

// `message` from bytes[range] without the field `skip` in it.
bool merge_around(google::protobuf::MessageLite& message, std::string_view bytes, Span range,
                  Span skip) {
  return merge(message, bytes, {range.begin, skip.begin}) &&
         merge(message, bytes, {skip.end, range.end});
}

bool read_split(std::string_view bytes, v1::Response& response, std::string_view& observations,
                BatchFields* batch_fields) {
  const Span all{0, bytes.size()};
  Span payload_field, payload;
  int payload_number = v1::Response::kStepFieldNumber;
  // Besides the payload, a Response has only its request_id: anything else (an error as
  // well as a batch) is left to protobuf, which knows which member of the oneof wins.
  if (!locate(bytes, all, payload_number, payload_field, payload, true,
              v1::Response::kRequestIdFieldNumber)) {
    payload_number = v1::Response::kResetFieldNumber;
    if (!locate(bytes, all, payload_number, payload_field, payload, true,
                v1::Response::kRequestIdFieldNumber)) {
      return false;
    }
  }
  Span batch_field, batch, observations_field, observations_content;
  if (!locate(bytes, payload, v1::StepResponse::kBatchFieldNumber, batch_field, batch) ||
      !locate(bytes, batch, v1::Batch::kObservationsFieldNumber, observations_field,
              observations_content)) {
    return false;
  }
  google::protobuf::MessageLite* answer;
  v1::Batch* out;
  if (payload_number == v1::Response::kStepFieldNumber) {
    answer = response.mutable_step();
    out = response.mutable_step()->mutable_batch();
  } else {
    answer = response.mutable_reset();
    out = response.mutable_reset()->mutable_batch();
  }
  if (!merge_around(response, bytes, all, payload_field) ||
      !merge_around(*answer, bytes, payload, batch_field)) {
    return false;
  }
  if (batch_fields) {
    batch_fields->read = true;
    batch_fields->before = bytes.substr(batch.begin, observations_field.begin - batch.begin);
    batch_fields->after = bytes.substr(observations_field.end, batch.end - observations_field.end);
  } else if (!merge_around(*out, bytes, batch, observations_field)) {
    return false;
  }
  observations = bytes.substr(observations_content.begin,
                              observations_content.end - observations_content.begin);
  return true;
}

}  // namespace

bool read_response(std::string_view bytes, v1::Response& response, std::string_view& observations,
                   BatchFields* batch_fields) {
  observations = {};
  if (batch_fields) *batch_fields = {};
  if (bytes.size() > static_cast<std::size_t>(INT_MAX)) return false;
  if (read_split(bytes, response, observations, batch_fields)) return response.IsInitialized();
  // The general case, from a clean message.
  if (batch_fields) *batch_fields = {};
  response.Clear();
  CodedInputStream input(reinterpret_cast<const std::uint8_t*>(bytes.data()),
                         static_cast<int>(bytes.size()));
  if (!response.MergeFromCodedStream(&input) || !input.ConsumedEntireMessage()) return false;
  if (response.has_step()) observations = response.step().batch().observations();
  if (response.has_reset()) observations = response.reset().batch().observations();
  return true;
}

}  // namespace svc::detail
