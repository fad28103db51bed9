#include "request_workers.h"

#include <malloc.h>
#include <sys/eventfd.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdint>
#include <cstring>
#include <stdexcept>
#include <string>
#include <utility>

#include "reply_message.h"

namespace svc::daemon {

RequestWorkers::RequestWorkers(ServerCore& core, int threads) : core_(core) {
  event_fd_ = eventfd(0, EFD_NONBLOCK | EFD_CLOEXEC);
  if (event_fd_ < 0) throw std::runtime_error(std::string("eventfd: ") + std::strerror(errno));
  for (int i = 0; i < std::max(threads, 1); ++i) threads_.emplace_back([this] { run(); });
}

RequestWorkers::~RequestWorkers() {
  stop();
  ::close(event_fd_);
}

void RequestWorkers::stop() {
  {
    std::lock_guard lock(mutex_);
    stopping_ = true;
    std::erase_if(jobs_, [](const Job& job) { return !job.request; });
    count_waiting();
  }
  job_ready_.notify_all();
  for (auto& t : threads_) t.join();
  threads_.clear();
}

void RequestWorkers::post(Job job) {
  {
    std::lock_guard lock(mutex_);
    if (stopping_) return;
    jobs_.push_back(std::move(job));
    count_waiting();
  }
  job_ready_.notify_one();
}

void RequestWorkers::count_waiting() {
  waiting_.store(
      static_cast<std::size_t>(std::count_if(
          jobs_.begin(), jobs_.end(), [](const Job& job) { return job.request != nullptr; })),
      std::memory_order_relaxed);
}

void RequestWorkers::post_housekeeping() {
  post(Job{});
}

void RequestWorkers::take_done(std::vector<Done>& out) {
  std::uint64_t count;
  // Reset before taking: a job finished after the take sets it again.
  [[maybe_unused]] const auto n = ::read(event_fd_, &count, sizeof count);
  std::lock_guard lock(mutex_);
  for (auto& d : done_) out.push_back(std::move(d));
  done_.clear();
}

void RequestWorkers::run() {
  Reply reply;
  for (;;) {
    Job job;
    {
      std::unique_lock lock(mutex_);
      job_ready_.wait(lock, [&] { return stopping_ || !jobs_.empty(); });
      if (jobs_.empty()) return;  // stopping, and every request posted taken
      job = std::move(jobs_.front());
      jobs_.pop_front();
      count_waiting();
    }
    Done done;
    if (job.request) {
      serve(job, reply, done);
    } else {
      housekeeping();
    }
    {
      std::lock_guard lock(mutex_);
      done_.push_back(std::move(done));
    }
    const std::uint64_t one = 1;
    [[maybe_unused]] const auto n = ::write(event_fd_, &one, sizeof one);
  }
}

void RequestWorkers::serve(Job& job, Reply& reply, Done& done) {
  core_.serve(job.incoming.client(), *job.request, reply);
  done.reply = to_message(core_, job.incoming.client(), reply);
  done.incoming = std::move(job.incoming);
}

void RequestWorkers::housekeeping() {
  core_.reap_idle();
  // glibc keeps freed memory for reuse (main.cc raises its thresholds); once copies are gone
  // it goes back to the system. Trimming a large heap takes a while: better here than on the
  // socket thread.
  const std::uint64_t copies = core_.handles().copies_total();
  if (copies < copies_at_last_trim_) malloc_trim(0);
  copies_at_last_trim_ = copies;
}

}  // namespace svc::daemon
