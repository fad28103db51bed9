#include "http_request.h"

#include <algorithm>
#include <cctype>

namespace svc::daemon {
namespace {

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

bool is_token(std::string_view s) {
  static constexpr std::string_view kExtra = "!#$%&'*+-.^_`|~";
  return !s.empty() && std::all_of(s.begin(), s.end(), [](char c) {
    return std::isalnum(static_cast<unsigned char>(c)) || kExtra.find(c) != std::string_view::npos;
  });
}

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

std::size_t http_head_end(std::string_view in) {
  const std::size_t crlf = in.find("\r\n\r\n"), lf = in.find("\n\n");
  if (crlf == std::string_view::npos && lf == std::string_view::npos) return std::string_view::npos;
  return crlf < lf ? crlf + 4 : lf + 2;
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

std::string http_error_response(int status, const std::string& reason) {
  return http_response(status, "text/plain; charset=utf-8", reason + "\n", false);
}

}  // namespace svc::daemon
