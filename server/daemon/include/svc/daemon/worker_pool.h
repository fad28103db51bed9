// A small pool of threads that live as long as the server, so that a large batch is stepped
// on every core without paying for thread creation per request.
#pragma once

#include <condition_variable>
#include <cstdint>
#include <exception>
#include <functional>
#include <mutex>
#include <thread>
#include <vector>

namespace svc::daemon {

class WorkerPool {
 public:
  // `threads` counts the caller: 1 runs everything on the caller, N starts N - 1 threads.
  explicit WorkerPool(int threads);
  ~WorkerPool();
  WorkerPool(const WorkerPool&) = delete;
  WorkerPool& operator=(const WorkerPool&) = delete;

  int size() const { return static_cast<int>(threads_.size()) + 1; }

  // Calls fn(begin, end) over `parts` contiguous, disjoint ranges covering [0, n) (parts is
  // clamped to 1..4 x size()). Ranges are claimed by whoever is free, the caller included,
  // and the caller waits only for ranges a worker has started: on a loaded machine, a worker
  // the scheduler has not run yet costs nothing. Returns when every range is done and
  // rethrows the first exception a range threw. Several threads may call it at once: while
  // one call has the pool, the others run their whole range on their own thread.
  void parallel_for(int n, int parts, const std::function<void(int, int)>& fn);

 private:
  void run();
  // Runs unclaimed ranges of the current task until none is left. `lock` is held on entry
  // and exit.
  void work(std::unique_lock<std::mutex>& lock);
  static void range_of(int n, int parts, int part, int& begin, int& end);

  std::vector<std::thread> threads_;
  std::mutex mutex_;
  std::condition_variable work_ready_, work_done_;
  bool stopping_ = false;
  const std::function<void(int, int)>* task_ = nullptr;
  int task_n_ = 0, task_parts_ = 0, next_part_ = 0, running_ = 0;
  std::exception_ptr failure_;
};

}  // namespace svc::daemon
