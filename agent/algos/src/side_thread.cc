#include "svc/agent/side_thread.h"

#include <chrono>
#include <stdexcept>

namespace svc::agent {
namespace {

// How long each side spins before it sleeps: the side thread for its next job (the jobs of
// one update follow each other within microseconds), the caller for the side job's end.
constexpr std::chrono::microseconds kSideSpin{50}, kCallerSpin{100};

void pause() {
#if defined(__x86_64__) || defined(__i386__)
  __builtin_ia32_pause();
#endif
}

// Spins until ready() is true or `budget` has passed; returns ready()'s last answer.
template <class Ready>
bool spin(std::chrono::microseconds budget, Ready ready) {
  const auto until = std::chrono::steady_clock::now() + budget;
  for (;;) {
    for (int i = 0; i < 64; ++i) {
      if (ready()) return true;
      pause();
    }
    if (std::chrono::steady_clock::now() >= until) return ready();
  }
}

}  // namespace

SideThread::~SideThread() {
  if (!thread_.joinable()) return;
  {
    std::lock_guard lock(mutex_);
    stop_ = true;
  }
  wake_.notify_one();
  thread_.join();
}

void SideThread::serve() {
  const auto has_job = [this] { return job_.load(std::memory_order_acquire) != nullptr; };
  for (;;) {
    if (!spin(kSideSpin, has_job)) {
      std::unique_lock lock(mutex_);
      side_asleep_ = true;
      wake_.wait(lock, [&] { return stop_ || has_job(); });
      side_asleep_ = false;
      if (stop_) return;
    }
    const std::function<void()>* job = job_.load(std::memory_order_acquire);
    std::exception_ptr error;
    try {
      (*job)();
    } catch (...) {
      error = std::current_exception();
    }
    error_ = error;
    job_.store(nullptr, std::memory_order_relaxed);
    busy_.store(false, std::memory_order_release);
    std::lock_guard lock(mutex_);
    if (caller_asleep_) done_.notify_one();
  }
}

void SideThread::hand_over(const std::function<void()>& job) {
  if (!thread_.joinable()) thread_ = std::thread([this] { serve(); });
  error_ = nullptr;
  busy_.store(true, std::memory_order_relaxed);
  job_.store(&job, std::memory_order_release);
  std::lock_guard lock(mutex_);
  if (side_asleep_) wake_.notify_one();
}

void SideThread::wait() {
  const auto finished = [this] { return !busy_.load(std::memory_order_acquire); };
  if (!spin(kCallerSpin, finished)) {
    std::unique_lock lock(mutex_);
    caller_asleep_ = true;
    done_.wait(lock, finished);
    caller_asleep_ = false;
  }
  started_ = nullptr;
  if (error_) std::rethrow_exception(error_);
}

void SideThread::start(std::function<void()> job) {
  if (busy_.load(std::memory_order_acquire))
    throw std::logic_error("SideThread::start: the last job was not waited for");
  started_ = std::move(job);
  hand_over(started_);
}

void SideThread::run(const std::function<void()>& side, const std::function<void()>& here) {
  hand_over(side);
  std::exception_ptr mine;
  try {
    here();
  } catch (...) {
    mine = std::current_exception();
  }
  try {
    wait();
  } catch (...) {
    if (!mine) throw;
  }
  if (mine) std::rethrow_exception(mine);
}

}  // namespace svc::agent
