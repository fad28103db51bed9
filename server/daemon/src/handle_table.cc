#include "svc/daemon/handle_table.h"

#include <algorithm>
#include <random>
#include <utility>

#include "svc/daemon/request_error.h"

namespace svc::daemon {

HandleTable::HandleTable() {
  // Ids start at a random point so that a handle of an earlier server process, sent to this
  // one after a restart, is NOT_FOUND rather than somebody else's new handle.
  std::random_device rd;
  const std::uint64_t epoch = (std::uint64_t{rd()} << 8 | (rd() & 0xff)) & 0xffffff;
  next_id_ = (epoch << 40) | 1;
}

HandleTable::Reservation::Reservation(Reservation&& other) noexcept
    : table_(std::exchange(other.table_, nullptr)), footprint_(other.footprint_) {}

HandleTable::Reservation::~Reservation() {
  if (table_) table_->release(footprint_);
}

HandleTable::Reservation HandleTable::reserve(const Footprint& footprint,
                                              const std::function<void(const Footprint&)>& check) {
  std::lock_guard lock(mutex_);
  check(in_use_);
  in_use_ += footprint;
  return Reservation(this, footprint);
}

void HandleTable::release(const Footprint& footprint) {
  std::lock_guard lock(mutex_);
  in_use_ -= footprint;
}

std::shared_ptr<Handle> HandleTable::add(Handle handle, Reservation reservation) {
  auto shared = std::make_shared<Handle>(std::move(handle));
  std::lock_guard lock(mutex_);
  shared->id = next_id_++;
  if (next_id_ == 0) next_id_ = 1;
  // The reservation is the handle's footprint now.
  shared->footprint = reservation.footprint_;
  reservation.table_ = nullptr;
  handles_.emplace(shared->id, shared);
  ++handles_per_owner_[shared->owner];
  return shared;
}

HandleTable::Map::iterator HandleTable::find(std::uint64_t id, std::string_view client) {
  auto it = handles_.find(id);
  if (it == handles_.end()) {
    throw RequestError(v1::Error::NOT_FOUND, "handle",
                       "handle " + std::to_string(id) +
                           " is not open on this server (closed, reaped after idling, or made "
                           "by an earlier server process); make a new one");
  }
  if (it->second->owner != client) {
    throw RequestError(v1::Error::PERMISSION_DENIED, "handle",
                       "handle " + std::to_string(id) + " belongs to another client");
  }
  return it;
}

std::shared_ptr<Handle> HandleTable::use(std::uint64_t id, std::string_view client,
                                         Clock::time_point now) {
  std::lock_guard lock(mutex_);
  const auto it = find(id, client);
  it->second->last_used = now;
  return it->second;
}

std::shared_ptr<const Handle> HandleTable::find_own(std::uint64_t id,
                                                    std::string_view client) const {
  std::lock_guard lock(mutex_);
  const auto it = handles_.find(id);
  if (it == handles_.end() || it->second->owner != client) return nullptr;
  return it->second;
}

void HandleTable::touch(Handle& handle, Clock::time_point when) {
  std::lock_guard lock(mutex_);
  handle.last_used = std::max(handle.last_used, when);
}

ClosedHandle HandleTable::erase(Map::iterator it, Clock::time_point now) {
  std::shared_ptr<Handle> h = std::move(it->second);
  handles_.erase(it);
  if (const auto owner = handles_per_owner_.find(h->owner);
      owner != handles_per_owner_.end() && --owner->second == 0) {
    handles_per_owner_.erase(owner);
  }
  const int copies = h->env->size();
  in_use_ -= h->footprint;
  const double idle_s = std::chrono::duration<double>(now - h->last_used).count();
  return ClosedHandle{h->id, h->owner, copies, idle_s, std::move(h)};
}

ClosedHandle HandleTable::close(std::uint64_t id, std::string_view client) {
  std::lock_guard lock(mutex_);
  return erase(find(id, client), Clock::now());
}

std::vector<ClosedHandle> HandleTable::reap(Clock::time_point now, Clock::duration timeout) {
  std::lock_guard lock(mutex_);
  std::vector<ClosedHandle> reaped;
  for (auto it = handles_.begin(); it != handles_.end();) {
    auto next = std::next(it);
    // Besides the table, only a request in progress holds a handle: that one is not idle.
    const bool in_use = it->second.use_count() > 1;
    if (!in_use && now - it->second->last_used > timeout) reaped.push_back(erase(it, now));
    it = next;
  }
  return reaped;
}

std::size_t HandleTable::size() const {
  std::lock_guard lock(mutex_);
  return handles_.size();
}

std::size_t HandleTable::clients() const {
  std::lock_guard lock(mutex_);
  return handles_per_owner_.size();
}

std::uint64_t HandleTable::copies_total() const {
  std::lock_guard lock(mutex_);
  return in_use_.copies;
}

Footprint HandleTable::in_use() const {
  std::lock_guard lock(mutex_);
  return in_use_;
}

}  // namespace svc::daemon
