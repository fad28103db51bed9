#include "client_queues.h"

#include <utility>

namespace svc::daemon {

bool ClientQueues::busy(std::string_view client) const {
  if (clients_.empty()) return false;
  const auto it = clients_.find(client);
  return it != clients_.end() && (it->second.busy || !it->second.held.empty());
}

void ClientQueues::start(std::string_view client) {
  auto it = clients_.find(client);
  if (it == clients_.end()) it = clients_.emplace(std::string(client), Queue{}).first;
  it->second.busy = true;
}

void ClientQueues::hold(std::string_view client, Incoming request) {
  auto it = clients_.find(client);
  if (it == clients_.end()) it = clients_.emplace(std::string(client), Queue{}).first;
  it->second.bytes += request.frames.back().size();
  it->second.held.push_back(std::move(request));
}

bool ClientQueues::finish(std::string_view client, Incoming& next) {
  const auto it = clients_.find(client);
  if (it == clients_.end()) return false;
  Queue& queue = it->second;
  queue.busy = false;
  if (queue.held.empty()) {
    clients_.erase(it);
    return false;
  }
  next = std::move(queue.held.front());
  queue.held.pop_front();
  queue.bytes -= next.frames.back().size();
  return true;
}

std::size_t ClientQueues::drop(std::string_view client) {
  const auto it = clients_.find(client);
  return it == clients_.end() ? 0 : ++it->second.dropped;
}

std::size_t ClientQueues::held(std::string_view client) const {
  const auto it = clients_.find(client);
  return it == clients_.end() ? 0 : it->second.held.size();
}

std::size_t ClientQueues::held_bytes(std::string_view client) const {
  const auto it = clients_.find(client);
  return it == clients_.end() ? 0 : it->second.bytes;
}

}  // namespace svc::daemon
