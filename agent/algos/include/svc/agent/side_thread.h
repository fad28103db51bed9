// A second thread for a learner's update. An actor-critic's two networks are independent
// until the advantages and again until the gradient norm, so their passes can run side by
// side: on this machine's two cores the update then takes the longer of the two instead of
// their sum, and since each network still computes exactly what it computed alone (the same
// sums in the same order), the results do not change by one bit.
//
// An update hands the thread several jobs in a row (a2c four, ppo four a minibatch), each a
// few hundred microseconds. Waking a sleeping thread costs ~25 us a hand-over on this
// machine (measured both ways: the wake and the wait for its end), so both sides first spin
// for a short while - the side thread for the next job, the caller for the job's
// end - and sleep only after that.
//
// start() and wait() hand it one job without waiting: a2c's lagged update (update_lag), which
// runs while the caller acts on the next rollout.
#pragma once

#include <atomic>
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
  // Starts `job` on the side thread and returns; wait() returns once it has, rethrowing its
  // exception. One job at a time: start() again only after wait().
  void start(std::function<void()> job);
  void wait();

 private:
  void hand_over(const std::function<void()>& job);
  void serve();

  std::atomic<const std::function<void()>*> job_{nullptr};
  std::atomic<bool> busy_{false};
  std::exception_ptr error_;  // the side job's, written before busy_ turns false
  std::mutex mutex_;          // for the sleeps, and guards the three flags below
  std::condition_variable wake_, done_;
  bool stop_ = false, side_asleep_ = false, caller_asleep_ = false;
  std::function<void()> started_;  // start()'s job, kept until wait()
  std::thread thread_;
};

}  // namespace svc::agent
