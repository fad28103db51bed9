// Reads a Response but for a batch's observations (the bulk of a reset's or step's reply),
// which are left where they arrived, in the received message, to be copied once, straight
// into the caller's Batch. Anything unusual on the wire (a field twice, a field this reader
// does not expect, malformed bytes) falls back to protobuf's own parser, so the result is
// always what protobuf would read.
#pragma once

#include <string_view>

#include "svc/v1/svc.pb.h"

namespace svc::detail {

// A Batch's serialized fields but its observations: the bytes before and after them.
struct BatchFields {
  bool read = false;  // false: the batch is in the Response, protobuf read it
  std::string_view before, after;
};

// Merges `bytes` into a cleared `response`; false when they are not a Response. For a reset
// or step, the batch's observations are set in `observations` (a view into `bytes`) and not
// in the batch; otherwise `observations` is the batch's own (or empty). With `batch_fields`,
// a reset's or step's batch is not read either, unless protobuf's parser has to read the
// whole reply: its other fields are left in `bytes` too, for decode_batch(BatchFields).
bool read_response(std::string_view bytes, v1::Response& response, std::string_view& observations,
                   BatchFields* batch_fields = nullptr);

}  // namespace svc::detail
