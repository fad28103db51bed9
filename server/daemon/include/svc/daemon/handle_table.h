// The handles a server holds: each one a VectorEnv owned by the client (ZeroMQ routing id)
// that made it, with the spec it was made with and when it was last used, for idle reaping.
// Several threads serve at once, so the table is locked, briefly: building, stepping and
// freeing a handle's copies happen outside the lock, and a request in progress holds its
// handle (shared_ptr) even if a reap takes it out of the table meanwhile.
#pragma once

#include <chrono>
#include <cstdint>
#include <functional>
#include <memory>
#include <mutex>
#include <string>
#include <string_view>
#include <unordered_map>
#include <vector>

#include "svc/sim/vector_env.h"
#include "svc/v1/svc.pb.h"

namespace svc::daemon {

using Clock = std::chrono::steady_clock;

// What a handle takes of the server's limits (Limits): its copies, their cells, and the memory
// they hold.
struct Footprint {
  std::uint64_t copies = 0;
  std::uint64_t cells = 0;  // copies x height x width
  std::uint64_t bytes = 0;  // what the copies hold, as make() estimates it
  Footprint& operator+=(const Footprint& o) {
    copies += o.copies;
    cells += o.cells;
    bytes += o.bytes;
    return *this;
  }
  Footprint& operator-=(const Footprint& o) {
    copies -= o.copies;
    cells -= o.cells;
    bytes -= o.bytes;
    return *this;
  }
};

struct Handle {
  std::uint64_t id = 0;
  std::string owner;  // the routing id of the client that made it
  std::unique_ptr<sim::VectorEnv> env;
  v1::EnvSpec spec;
  Footprint footprint;
  Clock::time_point last_used;  // guarded by the table's lock
};

// What is left of a handle once it is out of the table, for the log. It holds the last
// reference (unless a request still uses the handle), so that the copies are freed where it
// is dropped, outside the table's lock.
struct ClosedHandle {
  std::uint64_t id;
  std::string owner;
  int copies;
  double idle_s;
  std::shared_ptr<Handle> handle;
};

class HandleTable {
 public:
  HandleTable();

  // Room for a footprint, counted before the handle is built, so that two makes served
  // at once cannot both pass a limit only one of them fits under. Given back when dropped
  // unless add() took it.
  class Reservation {
   public:
    Reservation(Reservation&& other) noexcept;
    Reservation& operator=(Reservation&&) = delete;
    ~Reservation();

   private:
    friend class HandleTable;
    Reservation(HandleTable* table, const Footprint& footprint)
        : table_(table), footprint_(footprint) {}
    HandleTable* table_;
    Footprint footprint_;
  };

  // `check(in_use)` throws when `footprint` more does not fit.
  Reservation reserve(const Footprint& footprint,
                      const std::function<void(const Footprint& in_use)>& check);

  // Takes the handle and its reservation, gives it a fresh id (never 0, never reused by this
  // process, and unlikely to be one an earlier server process gave out) and returns it.
  std::shared_ptr<Handle> add(Handle handle, Reservation reservation);

  // The handle `id` of `client`, touched. RequestError NOT_FOUND for an unknown id,
  // PERMISSION_DENIED for another client's.
  std::shared_ptr<Handle> use(std::uint64_t id, std::string_view client, Clock::time_point now);

  // The handle `id` if it is `client`'s, untouched; nullptr otherwise.
  std::shared_ptr<const Handle> find_own(std::uint64_t id, std::string_view client) const;

  // Marks a handle used at `when`: at the end of a request too, so that a request longer than
  // the idle timeout does not leave its handle to be reaped the moment it ends.
  void touch(Handle& handle, Clock::time_point when);

  ClosedHandle close(std::uint64_t id, std::string_view client);

  // Takes out the handles untouched for longer than `timeout`, but none a request is using.
  std::vector<ClosedHandle> reap(Clock::time_point now, Clock::duration timeout);

  std::size_t size() const;
  // Clients holding at least one handle.
  std::size_t clients() const;
  std::uint64_t copies_total() const;
  Footprint in_use() const;  // reserved footprints included

 private:
  using Map = std::unordered_map<std::uint64_t, std::shared_ptr<Handle>>;
  Map::iterator find(std::uint64_t id, std::string_view client);
  ClosedHandle erase(Map::iterator it, Clock::time_point now);
  void release(const Footprint& footprint);

  mutable std::mutex mutex_;
  Map handles_;
  std::unordered_map<std::string, int> handles_per_owner_;  // for clients(), without a scan
  std::uint64_t next_id_;
  Footprint in_use_;  // reserved footprints included
};

}  // namespace svc::daemon
