#include "svc/agent/side_thread.h"

namespace svc::agent {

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
  std::unique_lock lock(mutex_);
  for (;;) {
    wake_.wait(lock, [this] { return stop_ || job_ != nullptr; });
    if (stop_) return;
    const std::function<void()>* job = job_;
    lock.unlock();
    std::exception_ptr error;
    try {
      (*job)();
    } catch (...) {
      error = std::current_exception();
    }
    lock.lock();
    error_ = error;
    job_ = nullptr;
    busy_ = false;
    done_.notify_one();
  }
}

void SideThread::run(const std::function<void()>& side, const std::function<void()>& here) {
  if (!thread_.joinable()) thread_ = std::thread([this] { serve(); });
  {
    std::lock_guard lock(mutex_);
    job_ = &side;
    busy_ = true;
    error_ = nullptr;
  }
  wake_.notify_one();
  std::exception_ptr mine;
  try {
    here();
  } catch (...) {
    mine = std::current_exception();
  }
  std::exception_ptr theirs;
  {
    std::unique_lock lock(mutex_);
    done_.wait(lock, [this] { return !busy_; });
    theirs = error_;
  }
  if (mine) std::rethrow_exception(mine);
  if (theirs) std::rethrow_exception(theirs);
}

}  // namespace svc::agent
