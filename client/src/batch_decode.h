// A protocol Batch as the client's Batch. Every column is checked against num_copies, so a
// malformed reply is a ProtocolError, never an out-of-bounds read.
#pragma once

#include <string_view>

#include "response_reader.h"
#include "svc/client/client.h"

namespace svc::detail {

// `observations` are the batch's: in.observations(), or the bytes read_response() left in
// the received message.
void decode_batch(const v1::Batch& in, std::string_view observations, Batch& out);

// The same from the wire, without a protobuf Batch in between: each column straight into
// `out` (the metrics into their Info structs). Takes the encoding svc-server writes (each
// field once, packed columns, their sizes matching num_copies); anything else, valid or not,
// is read by protobuf's parser and decode_batch(), so the result, or the error, is always
// theirs. Throws ProtocolError for bytes that are no Batch.
void decode_batch(const BatchFields& in, std::string_view observations, Batch& out);

}  // namespace svc::detail
