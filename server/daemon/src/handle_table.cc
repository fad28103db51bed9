#include "svc/daemon/handle_table.h"

#include <random>

#include "svc/daemon/request_error.h"

namespace svc::daemon {

HandleTable::HandleTable() {
  // Ids start at a random point so that a handle of an earlier server process, sent to this
  // one after a restart, is NOT_FOUND rather than somebody else's new handle.
  std::random_device rd;
  const std::uint64_t epoch = (std::uint64_t{rd()} << 8 | (rd() & 0xff)) & 0xffffff;
  next_id_ = (epoch << 40) | 1;
}

Handle& HandleTable::add(Handle handle) {
  handle.id = next_id_++;
  if (next_id_ == 0) next_id_ = 1;
  copies_total_ += static_cast<std::uint64_t>(handle.env->size());
  cells_total_ += handle.cells;
  const std::uint64_t id = handle.id;
  return handles_.emplace(id, std::move(handle)).first->second;
}

Handle& HandleTable::find(std::uint64_t id, std::string_view client) {
  auto it = handles_.find(id);
  if (it == handles_.end()) {
    throw RequestError(v1::Error::NOT_FOUND, "handle",
                       "handle " + std::to_string(id) +
                           " is not open on this server (closed, reaped after idling, or made "
                           "by an earlier server process); make a new one");
  }
  if (it->second.owner != client) {
    throw RequestError(v1::Error::PERMISSION_DENIED, "handle",
                       "handle " + std::to_string(id) + " belongs to another client");
  }
  return it->second;
}

Handle& HandleTable::use(std::uint64_t id, std::string_view client, Clock::time_point now) {
  Handle& h = find(id, client);
  h.last_used = now;
  return h;
}

ClosedHandle HandleTable::erase(std::unordered_map<std::uint64_t, Handle>::iterator it,
                                Clock::time_point now) {
  Handle& h = it->second;
  ClosedHandle closed{h.id, std::move(h.owner), h.env->size(),
                      std::chrono::duration<double>(now - h.last_used).count()};
  copies_total_ -= static_cast<std::uint64_t>(h.env->size());
  cells_total_ -= h.cells;
  handles_.erase(it);
  return closed;
}

ClosedHandle HandleTable::close(std::uint64_t id, std::string_view client) {
  find(id, client);
  return erase(handles_.find(id), Clock::now());
}

std::vector<ClosedHandle> HandleTable::reap(Clock::time_point now, Clock::duration timeout) {
  std::vector<ClosedHandle> reaped;
  for (auto it = handles_.begin(); it != handles_.end();) {
    auto next = std::next(it);
    if (now - it->second.last_used > timeout) reaped.push_back(erase(it, now));
    it = next;
  }
  return reaped;
}

}  // namespace svc::daemon
