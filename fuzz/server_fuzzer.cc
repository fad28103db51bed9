// libFuzzer harness over svc-server's request decode and dispatch, in process: the exact
// path a client's bytes take, minus the socket. The first input byte picks one of three
// clients (so handle ownership is exercised), the rest is the request. One server core lives
// across inputs, so make/step/close sequences build up as the fuzzer mutates.
//
// Every input must be answered: the response must parse, carry a result or an error, and
// echo the request id whenever the request itself parsed. Anything else traps.
#include <chrono>
#include <cstdint>
#include <memory>
#include <string>
#include <string_view>

#include "svc/daemon/server_core.h"

namespace {

svc::daemon::Limits fuzz_limits() {
  svc::daemon::Limits limits;
  // Small, so that the fuzzer explores refusals too and memory stays bounded.
  limits.max_copies_total = 256;
  limits.max_copies_per_handle = 64;
  limits.max_grid_side = 96;
  limits.max_cells_total = 256ull * 96 * 96;
  limits.max_render_bytes = 8ull << 20;
  limits.idle_timeout_s = 60;
  return limits;
}

svc::daemon::ServerCore& core() {
  static svc::daemon::ServerCore server(fuzz_limits(), 1, nullptr);
  return server;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  static std::uint64_t inputs = 0;
  static const std::string clients[] = {"fuzz-client-a", "fuzz-client-b", "fuzz-client-c"};
  const std::string& client = clients[data[0] % 3];
  const std::string_view request(reinterpret_cast<const char*>(data) + 1, size - 1);

  const std::string reply = core().handle(client, request);

  svc::v1::Response response;
  if (!response.ParseFromString(reply)) __builtin_trap();
  if (response.payload_case() == svc::v1::Response::PAYLOAD_NOT_SET) __builtin_trap();
  svc::v1::Request parsed;
  if (parsed.ParseFromArray(request.data(), static_cast<int>(request.size())) &&
      response.request_id() != parsed.request_id()) {
    __builtin_trap();
  }
  // Reap now and then, as the daemon does, so that handles do not pile up forever.
  if (++inputs % 4096 == 0)
    core().reap_idle(std::chrono::steady_clock::now() + std::chrono::hours(1));
  return 0;
}
