// What svc-server counts for its operators (`--metrics`, docs/operations.md): requests by kind
// and status code, how long serving them took, and env steps. Every thread that serves counts
// into the same relaxed atomics, so a request costs a few uncontended increments and no lock;
// a scrape reads them while they move: each counter is exact, a page is not one instant.
#pragma once

#include <algorithm>
#include <array>
#include <atomic>
#include <chrono>
#include <cstdint>
#include <string_view>

#include "svc/v1/svc.pb.h"

namespace svc::daemon {

class RequestMetrics {
 public:
  // The payloads of svc.proto's Request, and kUnknown for a message that carries none the
  // server knows (or that could not be read at all).
  enum Kind : int { kHello, kMake, kReset, kStep, kRender, kClose, kPing, kUnknown, kKinds };
  // Error.Code's values are 0 (OK) ... 16.
  static constexpr int kCodes = 17;
  // The latency histogram's upper bounds: from a quick step (tens of µs) to a make of
  // thousands of big copies (seconds).
  static constexpr int kBuckets = 17;
  struct Bucket {
    std::int64_t upper_ns;
    std::string_view le;  // the bound as Prometheus' `le` label
  };
  static constexpr std::array<Bucket, kBuckets> kBucketBounds = {{
      {50'000, "5e-05"},
      {100'000, "0.0001"},
      {250'000, "0.00025"},
      {500'000, "0.0005"},
      {1'000'000, "0.001"},
      {2'500'000, "0.0025"},
      {5'000'000, "0.005"},
      {10'000'000, "0.01"},
      {25'000'000, "0.025"},
      {50'000'000, "0.05"},
      {100'000'000, "0.1"},
      {250'000'000, "0.25"},
      {500'000'000, "0.5"},
      {1'000'000'000, "1"},
      {2'500'000'000, "2.5"},
      {5'000'000'000, "5"},
      {10'000'000'000, "10"},
  }};

  static Kind kind_of(v1::Request::PayloadCase payload);
  static std::string_view name(Kind kind);

  // One request answered with `code` (OK when it was served), `took` to serve.
  void count(Kind kind, v1::Error::Code code, std::chrono::nanoseconds took) {
    const int c = code >= 0 && code < kCodes ? code : v1::Error::INTERNAL;
    requests_[kind][c].fetch_add(1, std::memory_order_relaxed);
    const std::int64_t ns = took.count();
    int b = 0;
    while (b < kBuckets && ns > kBucketBounds[b].upper_ns) ++b;
    latency_[kind].buckets[b].fetch_add(1, std::memory_order_relaxed);
    latency_[kind].sum_ns.fetch_add(static_cast<std::uint64_t>(std::max<std::int64_t>(ns, 0)),
                                    std::memory_order_relaxed);
  }
  // Copies stepped by a step request that was served.
  void count_env_steps(std::uint64_t steps) {
    env_steps_.fetch_add(steps, std::memory_order_relaxed);
  }

  std::uint64_t requests(Kind kind, int code) const {
    return requests_[kind][code].load(std::memory_order_relaxed);
  }
  // Requests of `kind` that took longer than bucket b - 1's bound and at most bucket b's;
  // b == kBuckets: longer than every bound.
  std::uint64_t latency_bucket(Kind kind, int b) const {
    return latency_[kind].buckets[b].load(std::memory_order_relaxed);
  }
  std::uint64_t latency_sum_ns(Kind kind) const {
    return latency_[kind].sum_ns.load(std::memory_order_relaxed);
  }
  std::uint64_t env_steps() const { return env_steps_.load(std::memory_order_relaxed); }

 private:
  struct Latency {
    std::array<std::atomic<std::uint64_t>, kBuckets + 1> buckets{};
    std::atomic<std::uint64_t> sum_ns{0};
  };
  std::array<std::array<std::atomic<std::uint64_t>, kCodes>, kKinds> requests_{};
  std::array<Latency, kKinds> latency_{};
  std::atomic<std::uint64_t> env_steps_{0};
};

}  // namespace svc::daemon
