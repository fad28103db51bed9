// A protocol Batch as the client's Batch. Every column is checked against num_copies, so a
// malformed reply is a ProtocolError, never an out-of-bounds read.
#pragma once

#include "svc/client/client.h"

namespace svc::detail {

void decode_batch(const v1::Batch& in, Batch& out);

}  // namespace svc::detail
