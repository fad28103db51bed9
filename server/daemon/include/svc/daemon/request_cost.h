// Roughly how long a request takes to serve, in nanoseconds of one core: enough to tell one
// that is done in a fraction of a millisecond (a hello, a step of a few hundred copies)
// from one that takes longer (a make or reset of many cells, a render, a step of thousands
// of copies, a close of a big handle). The socket loop serves the first kind itself and
// hands the second to a worker, so that a slow request never holds up a quick one.
#pragma once

#include <cstdint>

#include "svc/daemon/handle_table.h"
#include "svc/v1/svc.pb.h"

namespace svc::daemon {

// At most this and the socket thread serves the request itself: the longest a quick request
// can keep other clients' quick requests waiting.
inline constexpr std::uint64_t kQuickRequestNs = 250'000;

// `handle` is the request's handle if it names one of its client's, nullptr otherwise (the
// request is then refused, which is quick). The handle must not be in use meanwhile.
std::uint64_t request_cost_ns(const v1::Request& request, const Handle* handle);

}  // namespace svc::daemon
