// Waits for a condition that another process makes true (a log line, a file, a memory
// figure): polls every 50 ms, for at most `within`.
#pragma once

#include <chrono>
#include <thread>

namespace svc::testing {

template <typename F>
bool eventually(F ok, std::chrono::milliseconds within) {
  const auto end = std::chrono::steady_clock::now() + within;
  while (std::chrono::steady_clock::now() < end) {
    if (ok()) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  return ok();
}

}  // namespace svc::testing
