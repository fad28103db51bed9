// svc-server's `--metrics HOST:PORT`: a small HTTP/1.1 responder on a thread of its own that
// answers `GET /metrics` (and HEAD) with the page a callback writes, and anything else with a
// 4xx that says what it serves. It never touches the ZeroMQ socket, so a scrape, a slow
// scraper or a bad request cannot hold up the socket loop; each connection gets one answer
// and is closed, and a connection that does not send a whole request in time is dropped.
#pragma once

#include <spdlog/logger.h>

#include <functional>
#include <memory>
#include <string>
#include <string_view>
#include <thread>

namespace svc::daemon {

// What one request head (request line and headers) asks for.
struct HttpAnswer {
  int status = 200;
  bool head_only = false;  // HEAD: the headers without the page
  std::string reason;      // for a status other than 200: what went wrong, for a person
};

// Reads a complete request head (up to and including its blank line).
HttpAnswer answer_http_request(std::string_view head);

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
  void run();

  std::function<std::string()> page_;
  std::shared_ptr<spdlog::logger> log_;
  std::string address_;
  int listen_fd_ = -1;
  int wake_fd_ = -1;  // an eventfd: written to stop the thread
  std::thread thread_;
};

}  // namespace svc::daemon
