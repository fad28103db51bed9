// A second thread for a learner's update. An actor-critic's two networks are independent
// until the advantages and again until the gradient norm, so their passes can run side by
// side: on this machine's two cores the update then takes the longer of the two instead of
// their sum, and since each network still computes exactly what it computed alone (the same
// sums in the same order), the results do not change by one bit.
#pragma once

#include <condition_variable>
#include <exception>
#include <functional>
#include <mutex>
#include <thread>

namespace svc::agent {

class SideThread {
 public:
  SideThread() = default;
  SideThread(const SideThread&) = delete;
  SideThread& operator=(const SideThread&) = delete;
  ~SideThread();

  // Runs `side` on the side thread (started on the first call) and `here` on the caller's;
  // returns once both have, rethrowing an exception of either (the caller's first). The two
  // must not touch the same data.
  void run(const std::function<void()>& side, const std::function<void()>& here);

 private:
  void serve();

  std::mutex mutex_;
  std::condition_variable wake_, done_;
  const std::function<void()>* job_ = nullptr;
  bool busy_ = false, stop_ = false;
  std::exception_ptr error_;
  std::thread thread_;
};

}  // namespace svc::agent
