// The limits a server enforces so that no client can take it down. All but max_render_bytes
// are set on the command line and announced in the hello (ServerLimits); max_render_bytes has
// no flag and is not announced, so a client meets it only as a refused render.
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
  // Cells (copies x height x width) across all handles: the work of generating and freeing
  // maps, which copies and sides alone cannot bound.
  std::uint64_t max_cells_total = 1ull << 28;
  // Bytes the copies of all handles hold, as make() charges them: cells alone cannot bound
  // memory, since a copy's observation and explored map grow with view_radius and
  // memory_levels, not with its cells (256 copies of 8 x 8 at view_radius 32 with five
  // memory levels and the compass hold 300 MiB: 16,384 cells).
  std::uint64_t max_memory_total = 8ull << 30;
  // Largest raw picture a render may produce; PNG is encoded from it.
  std::uint64_t max_render_bytes = 256ull << 20;

  void to_proto(v1::ServerLimits* out) const;
};

}  // namespace svc::daemon
