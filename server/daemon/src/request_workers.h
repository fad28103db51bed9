// The threads that serve slow requests (request_cost.h), so that the socket thread never
// waits for one: each job is one request, served into the worker's own Reply and serialized
// into the ZeroMQ message that goes back; the socket thread collects finished jobs, woken by
// notify_fd(). Housekeeping (reaping idle handles, giving freed memory back) runs here too:
// freeing thousands of copies is slow work as well.
#pragma once

#include <atomic>
#include <condition_variable>
#include <deque>
#include <memory>
#include <mutex>
#include <thread>
#include <vector>
#include <zmq.hpp>

#include "incoming.h"
#include "svc/daemon/server_core.h"

namespace svc::daemon {

class RequestWorkers {
 public:
  struct Job {
    Incoming incoming;                     // empty for housekeeping
    std::unique_ptr<v1::Request> request;  // parsed by the socket thread
  };
  struct Done {
    Incoming incoming;  // empty for housekeeping
    zmq::message_t reply;
  };

  RequestWorkers(ServerCore& core, int threads);
  // As stop().
  ~RequestWorkers();
  RequestWorkers(const RequestWorkers&) = delete;
  RequestWorkers& operator=(const RequestWorkers&) = delete;

  void post(Job job);
  // Reap idle handles and give freed memory back to the system.
  void post_housekeeping();

  // Requests posted that no worker has started yet; any thread may ask.
  std::size_t waiting() const { return waiting_.load(std::memory_order_relaxed); }

  // Readable while finished jobs wait to be taken.
  int notify_fd() const { return event_fd_; }
  // Appends the finished jobs to `out`.
  void take_done(std::vector<Done>& out);

  // Stops taking jobs and waits until every request posted is served (a request posted is
  // one in hand: it gets its reply), whose results take_done() then gives. Housekeeping not
  // started is dropped.
  void stop();

 private:
  void run();
  void serve(Job& job, Reply& reply, Done& done);
  void housekeeping();
  void count_waiting();  // with mutex_ held

  ServerCore& core_;
  int event_fd_ = -1;
  std::mutex mutex_;
  std::condition_variable job_ready_;
  std::deque<Job> jobs_;
  std::atomic<std::size_t> waiting_{0};  // requests in jobs_, for waiting()
  std::vector<Done> done_;
  bool stopping_ = false;
  std::uint64_t copies_at_last_trim_ = 0;  // housekeeping's, one at a time
  std::vector<std::thread> threads_;
};

}  // namespace svc::daemon
