#include "metrics_server.h"

#include <arpa/inet.h>
#include <netdb.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/eventfd.h>
#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <chrono>
#include <cstring>
#include <stdexcept>
#include <vector>

#include "http_request.h"
#include "svc/daemon/metrics_page.h"

namespace svc::daemon {
namespace {

using namespace std::chrono_literals;

// A scrape's request head is a few hundred bytes; anything this long is not one.
constexpr std::size_t kMaxHeadBytes = 8 << 10;
// Scrapers at once (Prometheus sends one at a time per target); more are answered 503.
constexpr std::size_t kMaxConnections = 16;
// For the whole request head to arrive, and for the answer to be taken.
constexpr auto kRequestTimeout = 5s;
// After the answer, unread request bytes are read and dropped for this long before the
// connection is closed: closing on unread bytes would reset it and could lose the answer.
constexpr auto kDrainTime = 1s;

struct Endpoint {
  std::string host, port;
};

Endpoint split_address(const std::string& address) {
  const auto bad = [&](const std::string& why) {
    return std::runtime_error("--metrics " + address + ": " + why +
                              "; give HOST:PORT, [IPv6]:PORT or PORT (loopback)");
  };
  Endpoint e;
  if (!address.empty() && std::all_of(address.begin(), address.end(), ::isdigit)) {
    e = {"127.0.0.1", address};
  } else if (!address.empty() && address[0] == '[') {
    const std::size_t close = address.find(']');
    if (close == std::string::npos || close + 1 >= address.size() || address[close + 1] != ':') {
      throw bad("no port after the IPv6 address");
    }
    e = {address.substr(1, close - 1), address.substr(close + 2)};
  } else {
    const std::size_t colon = address.rfind(':');
    if (colon == std::string::npos) throw bad("no port");
    e = {address.substr(0, colon), address.substr(colon + 1)};
    if (e.host.empty()) e.host = "127.0.0.1";
    if (e.host == "*") e.host = "0.0.0.0";  // as ZeroMQ's tcp://*:PORT: every interface
  }
  if (e.port.empty() || e.port.size() > 5 ||
      !std::all_of(e.port.begin(), e.port.end(), ::isdigit) || std::stoi(e.port) > 65535) {
    throw bad("the port is not a number from 0 to 65535");
  }
  return e;
}

std::string numeric_address(const sockaddr_storage& addr) {
  char host[INET6_ADDRSTRLEN] = "?";
  int port = 0;
  if (addr.ss_family == AF_INET6) {
    const auto& a = reinterpret_cast<const sockaddr_in6&>(addr);
    inet_ntop(AF_INET6, &a.sin6_addr, host, sizeof host);
    port = ntohs(a.sin6_port);
    return "[" + std::string(host) + "]:" + std::to_string(port);
  }
  const auto& a = reinterpret_cast<const sockaddr_in&>(addr);
  inet_ntop(AF_INET, &a.sin_addr, host, sizeof host);
  port = ntohs(a.sin_port);
  return std::string(host) + ":" + std::to_string(port);
}

}  // namespace

struct MetricsServer::Connection {
  enum class State { kReading, kWriting, kDraining };
  int fd = -1;
  State state = State::kReading;
  std::string in, out;
  std::size_t sent = 0;
  Clock::time_point deadline;

  void answer(std::string response) {
    out = std::move(response);
    sent = 0;
    state = State::kWriting;
    deadline = Clock::now() + kRequestTimeout;
  }
};

MetricsServer::MetricsServer(const std::string& address, std::function<std::string()> page,
                             std::shared_ptr<spdlog::logger> log)
    : page_(std::move(page)), log_(std::move(log)) {
  const Endpoint e = split_address(address);
  addrinfo hints{};
  hints.ai_family = AF_UNSPEC;
  hints.ai_socktype = SOCK_STREAM;
  hints.ai_flags = AI_PASSIVE | AI_NUMERICSERV;
  addrinfo* found = nullptr;
  if (const int rc = getaddrinfo(e.host.c_str(), e.port.c_str(), &hints, &found); rc != 0) {
    throw std::runtime_error("--metrics " + address + ": " + gai_strerror(rc));
  }
  std::string why = "no address";
  for (addrinfo* a = found; a && listen_fd_ < 0; a = a->ai_next) {
    const int fd = ::socket(a->ai_family, a->ai_socktype | SOCK_NONBLOCK | SOCK_CLOEXEC, 0);
    if (fd < 0) continue;
    const int one = 1;
    setsockopt(fd, SOL_SOCKET, SO_REUSEADDR, &one, sizeof one);
    if (::bind(fd, a->ai_addr, a->ai_addrlen) == 0 && ::listen(fd, 16) == 0) {
      listen_fd_ = fd;
    } else {
      why = std::strerror(errno);
      ::close(fd);
    }
  }
  freeaddrinfo(found);
  if (listen_fd_ < 0) throw std::runtime_error("--metrics " + address + ": cannot bind: " + why);
  sockaddr_storage bound{};
  socklen_t length = sizeof bound;
  getsockname(listen_fd_, reinterpret_cast<sockaddr*>(&bound), &length);
  address_ = numeric_address(bound);
  wake_fd_ = eventfd(0, EFD_NONBLOCK | EFD_CLOEXEC);
  if (wake_fd_ < 0) {
    ::close(listen_fd_);
    throw std::runtime_error(std::string("eventfd: ") + std::strerror(errno));
  }
  thread_ = std::thread([this] { run(); });
}

MetricsServer::~MetricsServer() {
  const std::uint64_t one = 1;
  [[maybe_unused]] const auto n = ::write(wake_fd_, &one, sizeof one);
  if (thread_.joinable()) thread_.join();
  ::close(wake_fd_);
  ::close(listen_fd_);
}

void MetricsServer::run() {
  std::vector<Connection> connections;
  std::vector<pollfd> fds;
  for (;;) {
    const int timeout_ms = prepare_poll(connections, fds);
    if (::poll(fds.data(), fds.size(), timeout_ms) < 0 && errno != EINTR) {
      log_->error("metrics: poll failed ({}); metrics are no longer served", std::strerror(errno));
      break;
    }
    if (fds[0].revents) break;
    const auto now = Clock::now();
    for (std::size_t i = 0; i < connections.size(); ++i) {
      Connection& c = connections[i];
      if (!advance(c, fds[i + 2].revents, now)) {
        ::close(c.fd);
        c.fd = -1;
      }
    }
    // fds[] no longer matters past this point: closed connections go now.
    std::erase_if(connections, [](const Connection& c) { return c.fd < 0; });
    if (fds[1].revents & POLLIN) accept_connections(connections, now);
  }
  for (const Connection& c : connections) ::close(c.fd);
}

int MetricsServer::prepare_poll(const std::vector<Connection>& connections,
                                std::vector<pollfd>& fds) const {
  fds.clear();
  fds.push_back({wake_fd_, POLLIN, 0});
  fds.push_back({listen_fd_, POLLIN, 0});
  auto next_deadline = Clock::now() + 1h;
  for (const Connection& c : connections) {
    fds.push_back(
        {c.fd, c.state == Connection::State::kWriting ? short(POLLOUT) : short(POLLIN), 0});
    next_deadline = std::min(next_deadline, c.deadline);
  }
  const auto wait = std::chrono::ceil<std::chrono::milliseconds>(next_deadline - Clock::now());
  return static_cast<int>(std::max<long>(0, wait.count()));
}

bool MetricsServer::advance(Connection& c, short revents, Clock::time_point now) {
  constexpr short kReadable = POLLIN | POLLHUP | POLLERR;
  bool open = true;
  switch (c.state) {
    case Connection::State::kReading:
      if (revents & kReadable) open = read_request(c);
      break;
    case Connection::State::kWriting:
      if (revents & (POLLOUT | POLLERR)) open = write_answer(c, now);
      break;
    case Connection::State::kDraining:
      if (revents & kReadable) open = drain(c);
      break;
  }
  if (open && now >= c.deadline) open = pass_deadline(c);
  return open;
}

bool MetricsServer::read_request(Connection& c) {
  char buffer[4096];
  const ssize_t n = ::recv(c.fd, buffer, sizeof buffer, 0);
  if (n == 0 || (n < 0 && errno != EAGAIN && errno != EINTR)) return false;  // gone before asking
  if (n < 0) return true;
  c.in.append(buffer, static_cast<std::size_t>(n));
  const std::size_t end = http_head_end(c.in);
  if (end != std::string::npos && end <= kMaxHeadBytes) {
    c.answer(respond(std::string_view(c.in).substr(0, end)));
  } else if (c.in.size() > kMaxHeadBytes) {
    c.answer(http_error_response(
        431, "the request head is over " + std::to_string(kMaxHeadBytes) + " bytes"));
  }
  return true;
}

bool MetricsServer::write_answer(Connection& c, Clock::time_point now) {
  const ssize_t n = ::send(c.fd, c.out.data() + c.sent, c.out.size() - c.sent, MSG_NOSIGNAL);
  if (n < 0 && errno != EAGAIN && errno != EINTR) return false;
  if (n > 0 && (c.sent += static_cast<std::size_t>(n)) == c.out.size()) {
    ::shutdown(c.fd, SHUT_WR);
    c.state = Connection::State::kDraining;
    c.deadline = now + kDrainTime;
  }
  return true;
}

bool MetricsServer::drain(Connection& c) {
  char buffer[4096];
  const ssize_t n = ::recv(c.fd, buffer, sizeof buffer, 0);
  return !(n == 0 || (n < 0 && errno != EAGAIN && errno != EINTR));
}

bool MetricsServer::pass_deadline(Connection& c) {
  // An answer not taken, or a client that does not close.
  if (c.state != Connection::State::kReading) return false;
  c.answer(http_error_response(
      408, "no whole request within " + std::to_string(kRequestTimeout.count()) + " s"));
  return true;
}

std::string MetricsServer::respond(std::string_view head) {
  const HttpAnswer a = answer_http_request(head);
  if (a.status != 200) {
    log_->debug("metrics: answered {}: {}", a.status, a.reason);
    return http_error_response(a.status, a.reason);
  }
  try {
    return http_response(200, kMetricsContentType, page_(), a.head_only);
  } catch (const std::exception& e) {
    log_->error("metrics: cannot write the page: {}", e.what());
    return http_error_response(500, "svc-server could not write its metrics");
  }
}

void MetricsServer::accept_connections(std::vector<Connection>& connections,
                                       Clock::time_point now) {
  for (;;) {
    const int fd = ::accept4(listen_fd_, nullptr, nullptr, SOCK_NONBLOCK | SOCK_CLOEXEC);
    if (fd < 0) return;
    if (connections.size() >= kMaxConnections) {
      const std::string busy =
          http_error_response(503, "svc-server's metrics are busy with other scrapers");
      [[maybe_unused]] const auto n = ::send(fd, busy.data(), busy.size(), MSG_NOSIGNAL);
      ::close(fd);
      continue;
    }
    connections.push_back({fd, Connection::State::kReading, {}, {}, 0, now + kRequestTimeout});
  }
}

}  // namespace svc::daemon
