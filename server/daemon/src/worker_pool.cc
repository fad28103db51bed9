#include "svc/daemon/worker_pool.h"

#include <algorithm>
#include <utility>

namespace svc::daemon {

WorkerPool::WorkerPool(int threads) {
  for (int i = 1; i < std::max(threads, 1); ++i) threads_.emplace_back([this] { run(); });
}

WorkerPool::~WorkerPool() {
  {
    std::lock_guard lock(mutex_);
    stopping_ = true;
  }
  work_ready_.notify_all();
  for (auto& t : threads_) t.join();
}

void WorkerPool::range_of(int n, int parts, int part, int& begin, int& end) {
  const int base = n / parts, extra = n % parts;
  begin = part * base + std::min(part, extra);
  end = begin + base + (part < extra ? 1 : 0);
}

void WorkerPool::work(std::unique_lock<std::mutex>& lock) {
  while (task_ && next_part_ < task_parts_) {
    const int part = next_part_++;
    const auto* fn = task_;
    int begin, end;
    range_of(task_n_, task_parts_, part, begin, end);
    ++running_;
    lock.unlock();
    std::exception_ptr failure;
    try {
      (*fn)(begin, end);
    } catch (...) {
      failure = std::current_exception();
    }
    lock.lock();
    if (failure && !failure_) failure_ = failure;
    if (--running_ == 0) work_done_.notify_all();
  }
}

void WorkerPool::parallel_for(int n, int parts, const std::function<void(int, int)>& fn) {
  parts = std::clamp(parts, 1, 4 * size());
  if (threads_.empty() || parts == 1 || n <= 1) {
    fn(0, n);
    return;
  }
  std::unique_lock lock(mutex_);
  if (task_) {
    // Another request's batch has the pool: this one runs on its own thread rather than wait.
    lock.unlock();
    fn(0, n);
    return;
  }
  task_ = &fn;
  task_n_ = n;
  task_parts_ = std::min(parts, n);
  next_part_ = 0;
  failure_ = nullptr;
  work_ready_.notify_all();
  work(lock);
  work_done_.wait(lock, [this] { return running_ == 0; });
  task_ = nullptr;
  if (failure_) std::rethrow_exception(std::exchange(failure_, nullptr));
}

void WorkerPool::run() {
  std::unique_lock lock(mutex_);
  for (;;) {
    work_ready_.wait(lock, [&] { return stopping_ || (task_ && next_part_ < task_parts_); });
    if (stopping_) return;
    work(lock);
  }
}

}  // namespace svc::daemon
