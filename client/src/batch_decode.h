// A protocol Batch as the client's Batch. Every column is checked against num_copies, so a
// malformed reply is a ProtocolError, never an out-of-bounds read.
#pragma once

#include <string_view>

#include "svc/client/client.h"

namespace svc::detail {

// `observations` are the batch's: in.observations(), or the bytes read_response() left in
// the received message.
void decode_batch(const v1::Batch& in, std::string_view observations, Batch& out);

}  // namespace svc::detail
