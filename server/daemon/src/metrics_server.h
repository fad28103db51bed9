// svc-server's `--metrics HOST:PORT`: a small HTTP/1.1 responder on a thread of its own that
// answers `GET /metrics` (and HEAD) with the page a callback writes, and anything else with a
// 4xx that says what it serves. It never touches the ZeroMQ socket, so a scrape, a slow
// scraper or a bad request cannot hold up the socket loop; each connection gets one answer
// and is closed, and a connection that does not send a whole request in time is dropped.
#pragma once

#include <poll.h>
#include <spdlog/logger.h>

#include <chrono>
#include <functional>
#include <memory>
#include <string>
#include <string_view>
#include <thread>
#include <vector>

namespace svc::daemon {

class MetricsServer {
 public:
  // Binds `address`: "HOST:PORT", "[IPv6]:PORT" or "PORT" alone (loopback), a port of 0
  // picking a free one. Throws std::runtime_error naming the address when it cannot.
  MetricsServer(const std::string& address, std::function<std::string()> page,
                std::shared_ptr<spdlog::logger> log);
  ~MetricsServer();
  MetricsServer(const MetricsServer&) = delete;
  MetricsServer& operator=(const MetricsServer&) = delete;

  // The address bound, as HOST:PORT with the port picked, for the log and tools.
  const std::string& address() const { return address_; }

 private:
  using Clock = std::chrono::steady_clock;
  struct Connection;  // one scraper's, from accept to close

  // The server thread: polls the listening socket and the connections until woken to stop.
  void run();
  // Fills `fds` for poll(): the wake fd, the listening socket, then one per connection in
  // order. Returns how long poll() may wait: until the nearest connection's deadline, in ms.
  int prepare_poll(const std::vector<Connection>& connections, std::vector<pollfd>& fds) const;
  // Acts on what poll() reported for `c`, then on its deadline; false once it is to be closed.
  bool advance(Connection& c, short revents, Clock::time_point now);
  // The steps of advance() for each state of a connection; each false once it is to be closed.
  bool read_request(Connection& c);
  static bool write_answer(Connection& c, Clock::time_point now);
  static bool drain(Connection& c);
  static bool pass_deadline(Connection& c);
  // The answer to a whole request head: the page, or a 4xx or 5xx saying what went wrong.
  std::string respond(std::string_view head);
  // Takes every connection waiting on the listening socket; past kMaxConnections each new one
  // gets a 503 and is closed.
  void accept_connections(std::vector<Connection>& connections, Clock::time_point now);

  std::function<std::string()> page_;
  std::shared_ptr<spdlog::logger> log_;
  std::string address_;
  int listen_fd_ = -1;
  int wake_fd_ = -1;  // an eventfd: written to stop the thread
  std::thread thread_;
};

}  // namespace svc::daemon
