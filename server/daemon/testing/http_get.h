// A bare HTTP/1.1 client for tests and benchmarks of svc-server's metrics: one request on a
// fresh TCP connection, read until the server closes it.
#pragma once

#include <chrono>
#include <string>
#include <string_view>

namespace svc::testing {

struct HttpReply {
  int status = -1;   // -1: no status line came back
  std::string head;  // status line and headers
  std::string body;
};

// Sends `raw` (bytes as they go on the wire) to `address` (IPv4 HOST:PORT) and returns what
// comes back before the server closes, or what came by `within`. Throws std::runtime_error
// when it cannot connect.
HttpReply http_exchange(const std::string& address, std::string_view raw,
                        std::chrono::milliseconds within = std::chrono::seconds(10));

// GET `path` from `address`.
HttpReply http_get(const std::string& address, const std::string& path = "/metrics");

}  // namespace svc::testing
