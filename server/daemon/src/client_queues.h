// Each client's requests in order, one at a time: while a worker serves one of a client's
// requests, the client's later ones wait here, so that they are answered in request order
// and never two at once on the same handle. Other clients are not held up. Used by the
// socket thread only.
#pragma once

#include <deque>
#include <functional>
#include <string>
#include <string_view>
#include <unordered_map>

#include "incoming.h"

namespace svc::daemon {

class ClientQueues {
 public:
  // True while one of the client's requests is with a worker or held: a new one must wait.
  bool busy(std::string_view client) const;

  // A worker has one of the client's requests.
  void start(std::string_view client);

  // Holds a request of a busy client until its turn.
  void hold(std::string_view client, Incoming request);

  // The worker is done: the client's next held request (the client is then no longer busy;
  // start() again if that one goes to a worker too), or false when none is held.
  bool finish(std::string_view client, Incoming& next);

  // Counts a request of a busy client dropped unanswered; returns how many were since the
  // client last had nothing waiting.
  std::size_t drop(std::string_view client);

  // Requests, and their bytes, held for one client.
  std::size_t held(std::string_view client) const;
  std::size_t held_bytes(std::string_view client) const;

 private:
  struct Queue {
    bool busy = false;
    std::deque<Incoming> held;
    std::size_t bytes = 0;
    std::size_t dropped = 0;
  };
  // Looked up by string_view, without building a string for each request.
  struct Hash {
    using is_transparent = void;
    std::size_t operator()(std::string_view s) const { return std::hash<std::string_view>{}(s); }
  };
  std::unordered_map<std::string, Queue, Hash, std::equal_to<>> clients_;
};

}  // namespace svc::daemon
