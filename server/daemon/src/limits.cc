#include "svc/daemon/limits.h"

namespace svc::daemon {

void Limits::to_proto(v1::ServerLimits* out) const {
  out->set_max_copies_total(max_copies_total);
  out->set_max_copies_per_handle(max_copies_per_handle);
  out->set_max_grid_side(max_grid_side);
  out->set_max_message_bytes(max_message_bytes);
  out->set_idle_timeout_s(idle_timeout_s);
  out->set_max_cells_total(max_cells_total);
  out->set_max_memory_total(max_memory_total);
}

}  // namespace svc::daemon
