// The limits a server enforces so that no client can take it down: all of them set on the
// command line and announced in the hello.
#pragma once

#include <cstdint>

#include "svc/v1/svc.pb.h"

namespace svc::daemon {

struct Limits {
  std::uint32_t max_copies_total = 16384;
  std::uint32_t max_copies_per_handle = 4096;
  std::uint32_t max_grid_side = 1024;
  // Inbound; ZeroMQ drops the connection of a peer that sends more (ZMQ_MAXMSGSIZE).
  std::uint64_t max_message_bytes = 64ull << 20;
  std::uint32_t idle_timeout_s = 600;  // 0: handles are never reaped
  // Cells (copies x height x width) across all handles: memory is what a big make costs, and
  // copies and sides alone cannot bound it (4096 copies of 1024 x 1024 would be 12 GiB).
  std::uint64_t max_cells_total = 1ull << 28;
  // Largest raw picture a render may produce; PNG is encoded from it.
  std::uint64_t max_render_bytes = 256ull << 20;

  void to_proto(v1::ServerLimits* out) const;
};

}  // namespace svc::daemon
