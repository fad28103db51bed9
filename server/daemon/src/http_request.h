// The little of HTTP/1.1 that svc-server's metrics speak: a request head read for what it asks
// for, and the response that answers it. Kept apart from the socket handling
// (metrics_server.cc), so that each can be read without the other.
#pragma once

#include <cstddef>
#include <string>
#include <string_view>

namespace svc::daemon {

// What one request head (request line and headers) asks for.
struct HttpAnswer {
  int status = 200;
  bool head_only = false;  // HEAD: the headers without the page
  std::string reason;      // for a status other than 200: what went wrong, for a person
};

// Reads a complete request head (up to and including its blank line).
HttpAnswer answer_http_request(std::string_view head);

// The end of the head at the start of `in`: just past its blank line, or npos while it is not
// complete.
std::size_t http_head_end(std::string_view in);

// A whole response; the connection closes after it.
std::string http_response(int status, std::string_view content_type, std::string_view body,
                          bool head_only);
// A response whose body is `reason`, in plain text.
std::string http_error_response(int status, const std::string& reason);

}  // namespace svc::daemon
