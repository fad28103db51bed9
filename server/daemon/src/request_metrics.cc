#include "svc/daemon/request_metrics.h"

namespace svc::daemon {

RequestMetrics::Kind RequestMetrics::kind_of(v1::Request::PayloadCase payload) {
  switch (payload) {
    case v1::Request::kHello:
      return kHello;
    case v1::Request::kMake:
      return kMake;
    case v1::Request::kReset:
      return kReset;
    case v1::Request::kStep:
      return kStep;
    case v1::Request::kRender:
      return kRender;
    case v1::Request::kClose:
      return kClose;
    case v1::Request::kPing:
      return kPing;
    case v1::Request::PAYLOAD_NOT_SET:
      break;
  }
  return kUnknown;
}

std::string_view RequestMetrics::name(Kind kind) {
  // The names of Request's payload fields, as the log writes them.
  static constexpr std::array<std::string_view, kKinds> kNames = {
      "hello", "make", "reset", "step", "render", "close", "ping", "unknown"};
  return kNames[kind];
}

}  // namespace svc::daemon
