// The handles a server holds: each one a VectorEnv owned by the client (ZeroMQ routing id)
// that made it, with the spec it was made with and when it was last used, for idle reaping.
#pragma once

#include <chrono>
#include <cstdint>
#include <memory>
#include <string>
#include <string_view>
#include <unordered_map>
#include <vector>

#include "svc/sim/vector_env.h"
#include "svc/v1/svc.pb.h"

namespace svc::daemon {

using Clock = std::chrono::steady_clock;

struct Handle {
  std::uint64_t id = 0;
  std::string owner;  // the routing id of the client that made it
  std::unique_ptr<sim::VectorEnv> env;
  v1::EnvSpec spec;
  std::uint64_t cells = 0;  // copies x height x width, counted against Limits::max_cells_total
  Clock::time_point last_used;
};

// What is left of a handle once it is gone, for the log.
struct ClosedHandle {
  std::uint64_t id;
  std::string owner;
  int copies;
  double idle_s;
};

class HandleTable {
 public:
  HandleTable();

  // Takes the handle, gives it a fresh id (never 0, never reused by this process, and
  // unlikely to be one an earlier server process gave out) and returns it.
  Handle& add(Handle handle);

  // The handle `id` of `client`, touched. RequestError NOT_FOUND for an unknown id,
  // PERMISSION_DENIED for another client's.
  Handle& use(std::uint64_t id, std::string_view client, Clock::time_point now);

  ClosedHandle close(std::uint64_t id, std::string_view client);

  // Removes the handles untouched for longer than `timeout`.
  std::vector<ClosedHandle> reap(Clock::time_point now, Clock::duration timeout);

  std::size_t size() const { return handles_.size(); }
  std::uint64_t copies_total() const { return copies_total_; }
  std::uint64_t cells_total() const { return cells_total_; }

 private:
  Handle& find(std::uint64_t id, std::string_view client);
  ClosedHandle erase(std::unordered_map<std::uint64_t, Handle>::iterator it, Clock::time_point now);

  std::unordered_map<std::uint64_t, Handle> handles_;
  std::uint64_t next_id_;
  std::uint64_t copies_total_ = 0;
  std::uint64_t cells_total_ = 0;
};

}  // namespace svc::daemon
