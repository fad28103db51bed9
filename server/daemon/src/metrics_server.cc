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

#include "svc/daemon/metrics_page.h"

namespace svc::daemon {
namespace {

using Clock = std::chrono::steady_clock;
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

const char* status_text(int status) {
  switch (status) {
    case 200:
      return "OK";
    case 400:
      return "Bad Request";
    case 404:
      return "Not Found";
    case 405:
      return "Method Not Allowed";
    case 408:
      return "Request Timeout";
    case 431:
      return "Request Header Fields Too Large";
    case 500:
      return "Internal Server Error";
    case 503:
      return "Service Unavailable";
    case 505:
      return "HTTP Version Not Supported";
  }
  return "Error";
}

std::string http_response(int status, std::string_view content_type, std::string_view body,
                          bool head_only) {
  std::string out = "HTTP/1.1 " + std::to_string(status) + " " + status_text(status) + "\r\n";
  out += "Content-Type: ";
  out += content_type;
  out += "\r\nContent-Length: " + std::to_string(body.size()) + "\r\n";
  if (status == 405) out += "Allow: GET, HEAD\r\n";
  out += "Connection: close\r\n\r\n";
  if (!head_only) out += body;
  return out;
}

std::string error_response(int status, const std::string& reason) {
  return http_response(status, "text/plain; charset=utf-8", reason + "\n", false);
}

bool is_token(std::string_view s) {
  static constexpr std::string_view kExtra = "!#$%&'*+-.^_`|~";
  return !s.empty() && std::all_of(s.begin(), s.end(), [](char c) {
    return std::isalnum(static_cast<unsigned char>(c)) || kExtra.find(c) != std::string_view::npos;
  });
}

// The end of the head: just past its blank line, or npos while it is not complete.
std::size_t head_end(std::string_view in) {
  const std::size_t crlf = in.find("\r\n\r\n"), lf = in.find("\n\n");
  if (crlf == std::string_view::npos && lf == std::string_view::npos) return std::string_view::npos;
  return crlf < lf ? crlf + 4 : lf + 2;
}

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

struct Connection {
  enum class State { kReading, kWriting, kDraining };
  int fd = -1;
  State state = State::kReading;
  std::string in, out;
  std::size_t sent = 0;
  Clock::time_point deadline;
};

}  // namespace

HttpAnswer answer_http_request(std::string_view head) {
  const auto fail = [](int status, std::string reason) {
    return HttpAnswer{status, false, std::move(reason)};
  };
  std::size_t eol = head.find('\n');
  if (eol == std::string_view::npos) return fail(400, "the request line does not end");
  std::string_view line = head.substr(0, eol);
  if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
  const std::size_t sp1 = line.find(' ');
  const std::size_t sp2 = sp1 == std::string_view::npos ? sp1 : line.find(' ', sp1 + 1);
  if (sp2 == std::string_view::npos || line.find(' ', sp2 + 1) != std::string_view::npos) {
    return fail(400, "not an HTTP request line (METHOD /path HTTP/1.1)");
  }
  const std::string_view method = line.substr(0, sp1);
  std::string_view target = line.substr(sp1 + 1, sp2 - sp1 - 1);
  const std::string_view version = line.substr(sp2 + 1);
  if (!is_token(method)) return fail(400, "the request method is not an HTTP token");
  if (version.size() != 8 || version.substr(0, 5) != "HTTP/" || !std::isdigit(version[5]) ||
      version[6] != '.' || !std::isdigit(version[7])) {
    return fail(400, "not an HTTP version (HTTP/1.1)");
  }
  if (version[5] != '1') return fail(505, "svc-server's metrics speak HTTP/1.0 and HTTP/1.1");
  // Each header line is NAME: VALUE.
  for (std::size_t at = eol + 1; at < head.size();) {
    std::size_t end = head.find('\n', at);
    if (end == std::string_view::npos) end = head.size();
    std::string_view field = head.substr(at, end - at);
    if (!field.empty() && field.back() == '\r') field.remove_suffix(1);
    if (field.empty()) break;
    const std::size_t colon = field.find(':');
    if (colon == std::string_view::npos || !is_token(field.substr(0, colon))) {
      return fail(400, "a header line is not NAME: VALUE");
    }
    at = end + 1;
  }
  if (method != "GET" && method != "HEAD") {
    return fail(405, "svc-server's metrics answer GET and HEAD only");
  }
  // An absolute URI (as sent to a proxy) names the path after its authority.
  if (target.substr(0, 7) == "http://") {
    const std::size_t slash = target.find('/', 7);
    target = slash == std::string_view::npos ? std::string_view("/") : target.substr(slash);
  }
  if (target.empty() || target[0] != '/') return fail(400, "the request target is not a path");
  const std::string_view path = target.substr(0, target.find('?'));
  if (path != "/metrics") return fail(404, "svc-server serves its metrics at /metrics only");
  return HttpAnswer{200, method == "HEAD", ""};
}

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
  const auto answer = [&](Connection& c, std::string response) {
    c.out = std::move(response);
    c.sent = 0;
    c.state = Connection::State::kWriting;
    c.deadline = Clock::now() + kRequestTimeout;
  };
  for (;;) {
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
    if (::poll(fds.data(), fds.size(), static_cast<int>(std::max<long>(0, wait.count()))) < 0 &&
        errno != EINTR) {
      log_->error("metrics: poll failed ({}); metrics are no longer served", std::strerror(errno));
      break;
    }
    if (fds[0].revents) break;
    const auto now = Clock::now();
    for (std::size_t i = 0; i < connections.size(); ++i) {
      Connection& c = connections[i];
      const short revents = fds[i + 2].revents;
      bool done = false;
      if (c.state == Connection::State::kReading && (revents & (POLLIN | POLLHUP | POLLERR))) {
        char buffer[4096];
        const ssize_t n = ::recv(c.fd, buffer, sizeof buffer, 0);
        if (n == 0 || (n < 0 && errno != EAGAIN && errno != EINTR)) {
          done = true;  // gone before asking anything
        } else if (n > 0) {
          c.in.append(buffer, static_cast<std::size_t>(n));
          const std::size_t end = head_end(c.in);
          if (end != std::string::npos && end <= kMaxHeadBytes) {
            const HttpAnswer a = answer_http_request(std::string_view(c.in).substr(0, end));
            if (a.status == 200) {
              try {
                answer(c, http_response(200, kMetricsContentType, page_(), a.head_only));
              } catch (const std::exception& e) {
                log_->error("metrics: cannot write the page: {}", e.what());
                answer(c, error_response(500, "svc-server could not write its metrics"));
              }
            } else {
              log_->debug("metrics: answered {}: {}", a.status, a.reason);
              answer(c, error_response(a.status, a.reason));
            }
          } else if (c.in.size() > kMaxHeadBytes) {
            answer(c, error_response(431, "the request head is over " +
                                              std::to_string(kMaxHeadBytes) + " bytes"));
          }
        }
      } else if (c.state == Connection::State::kWriting && (revents & (POLLOUT | POLLERR))) {
        const ssize_t n = ::send(c.fd, c.out.data() + c.sent, c.out.size() - c.sent, MSG_NOSIGNAL);
        if (n < 0 && errno != EAGAIN && errno != EINTR) {
          done = true;
        } else if (n > 0 && (c.sent += static_cast<std::size_t>(n)) == c.out.size()) {
          ::shutdown(c.fd, SHUT_WR);
          c.state = Connection::State::kDraining;
          c.deadline = now + kDrainTime;
        }
      } else if (c.state == Connection::State::kDraining &&
                 (revents & (POLLIN | POLLHUP | POLLERR))) {
        char buffer[4096];
        const ssize_t n = ::recv(c.fd, buffer, sizeof buffer, 0);
        done = n == 0 || (n < 0 && errno != EAGAIN && errno != EINTR);
      }
      if (!done && now >= c.deadline) {
        if (c.state == Connection::State::kReading) {
          answer(c, error_response(408, "no whole request within " +
                                            std::to_string(kRequestTimeout.count()) + " s"));
        } else {
          done = true;  // an answer not taken, or a client that does not close
        }
      }
      if (done) {
        ::close(c.fd);
        c.fd = -1;
      }
    }
    // fds[] no longer matters past this point: closed connections go now.
    std::erase_if(connections, [](const Connection& c) { return c.fd < 0; });
    if (fds[1].revents & POLLIN) {
      for (;;) {
        const int fd = ::accept4(listen_fd_, nullptr, nullptr, SOCK_NONBLOCK | SOCK_CLOEXEC);
        if (fd < 0) break;
        if (connections.size() >= kMaxConnections) {
          const std::string busy =
              error_response(503, "svc-server's metrics are busy with other scrapers");
          [[maybe_unused]] const auto n = ::send(fd, busy.data(), busy.size(), MSG_NOSIGNAL);
          ::close(fd);
          continue;
        }
        connections.push_back({fd, Connection::State::kReading, {}, {}, 0, now + kRequestTimeout});
      }
    }
  }
  for (const Connection& c : connections) ::close(c.fd);
}

}  // namespace svc::daemon
