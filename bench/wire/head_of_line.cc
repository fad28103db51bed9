#include "head_of_line.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <functional>
#include <thread>
#include <vector>

#include "moves.h"
#include "svc/client/client.h"

namespace svc::bench {
namespace {

using Clock = std::chrono::steady_clock;
using namespace std::chrono_literals;

double seconds_since(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
}

Latency summarise(std::vector<double> ms) {
  Latency l;
  l.samples = static_cast<long>(ms.size());
  if (ms.empty()) return l;
  std::sort(ms.begin(), ms.end());
  const auto at = [&](double q) {
    const auto i = static_cast<std::size_t>(std::ceil(q * double(ms.size()))) - 1;
    return ms[std::min(i, ms.size() - 1)];
  };
  l.p50_ms = at(0.50);
  l.p99_ms = at(0.99);
  l.max_ms = ms.back();
  return l;
}

void print_latency(const char* what, const Latency& l) {
  std::printf("    light client %-28s p50 %7.3f ms  p99 %8.3f ms  max %8.3f ms  (%ld steps)\n",
              what, l.p50_ms, l.p99_ms, l.max_ms, l.samples);
  std::fflush(stdout);
}

void print_heavy(const char* what, const char* unit, const HeavyRun& run) {
  std::printf("  %s: %.3g %s alone, %.3g beside (%.2f x)\n", what, run.alone_per_s, unit,
              run.beside_per_s, run.beside_per_s / run.alone_per_s);
  print_latency("beside it:", run.light);
}

// A training loop in miniature: one 12 x 12 copy stepped in lock-step, each step timed.
class LightClient {
 public:
  explicit LightClient(const std::string& endpoint) : client_(endpoint) {
    v1::EnvConfig config;
    config.set_height(12);
    config.set_width(12);
    config.set_max_steps(200);
    config.set_collision(v1::COLLISION_BUMP);
    handle_ = client_.make(config, 1, 3).handle;
    client_.reset(handle_);
    for (int i = 0; i < 200; ++i) step();  // warm: connections, buffers, caches
  }
  ~LightClient() { client_.close(handle_); }

  // Steps until `stop` is set; the latencies of those steps.
  std::vector<double> run(const std::atomic<bool>& stop) {
    std::vector<double> ms;
    ms.reserve(1 << 16);
    while (!stop.load(std::memory_order_relaxed)) {
      const auto t0 = Clock::now();
      step();
      ms.push_back(std::chrono::duration<double, std::milli>(Clock::now() - t0).count());
    }
    return ms;
  }

 private:
  void step() {
    // Moves only, never STOP: the episode goes on to max_steps.
    state_ = state_ * 1664525u + 1013904223u;
    action_[0] = static_cast<std::uint8_t>((state_ >> 16) % 4);
    client_.step(handle_, action_, batch_);
  }

  Client client_;
  std::uint64_t handle_ = 0;
  std::uint32_t state_ = 11;
  std::uint8_t action_[1] = {0};
  Batch batch_;
};

// Times `heavy()` alone, then again while the light client steps; the light client's
// latencies are those of the second run.
HeavyRun alone_and_beside(LightClient& light, double work, const std::function<void()>& heavy) {
  HeavyRun run;
  auto t0 = Clock::now();
  heavy();
  run.alone_per_s = work / seconds_since(t0);

  std::atomic<bool> stop{false};
  std::vector<double> ms;
  std::thread light_thread([&] { ms = light.run(stop); });
  std::this_thread::sleep_for(50ms);  // the light client is stepping before the heavy one starts
  t0 = Clock::now();
  heavy();
  run.beside_per_s = work / seconds_since(t0);
  stop = true;
  light_thread.join();
  run.light = summarise(std::move(ms));
  return run;
}

}  // namespace

HeadOfLine measure_head_of_line(const std::string& endpoint, const HeadOfLineWork& work) {
  HeadOfLine result;
  LightClient light(endpoint);
  // Heavy requests take seconds on a loaded machine; the default 10 s deadline is for training.
  ClientOptions patient;
  patient.deadline = 300s;
  Client heavy(endpoint, patient);

  std::printf("(e) head-of-line: a lock-step client stepping one 12x12 env\n");
  {
    std::atomic<bool> stop{false};
    std::vector<double> ms;
    std::thread light_thread([&] { ms = light.run(stop); });
    std::this_thread::sleep_for(std::chrono::duration<double>(work.light_alone_s));
    stop = true;
    light_thread.join();
    result.light_alone = summarise(std::move(ms));
  }
  print_latency("alone:", result.light_alone);

  v1::EnvConfig big;
  big.set_height(512);
  big.set_width(512);
  big.set_cell_px(8);
  const auto render_loop = [&] {
    for (int i = 0; i < work.render_loops; ++i) {
      const auto h = heavy.make(big, 1, 100 + i).handle;
      heavy.reset(h);
      const Rendered picture = heavy.render(h);
      if (picture.data.empty()) throw std::runtime_error("render gave an empty picture");
      heavy.close(h);
    }
  };
  {
    // One loop first, unmeasured: the server's allocator and the kernel's pages warm up.
    const auto h = heavy.make(big, 1, 99).handle;
    heavy.reset(h);
    heavy.render(h);
    heavy.close(h);
  }
  result.render_loop = alone_and_beside(light, work.render_loops, render_loop);
  print_heavy("(a) beside make 512x512 + reset + render(cell_px 8) + close", "loops/s",
              result.render_loop);

  constexpr int kCopies = 4096;
  v1::EnvConfig bump;  // 100 x 100 paper maps
  bump.set_collision(v1::COLLISION_BUMP);
  const auto h = heavy.make(bump, kCopies, 7).handle;
  heavy.reset(h);
  const auto actions = svc::bench::move_cycle(kCopies, 5);
  Batch batch;
  int k = 0;
  for (int i = 0; i < 10; ++i) heavy.step(h, actions[k++ & 7], batch);
  result.big_steps = alone_and_beside(light, double(work.big_steps) * kCopies, [&] {
    for (int i = 0; i < work.big_steps; ++i) heavy.step(h, actions[k++ & 7], batch);
  });
  heavy.close(h);
  print_heavy("(b) beside steps of 4096 copies of 100x100", "env steps/s", result.big_steps);
  return result;
}

}  // namespace svc::bench
