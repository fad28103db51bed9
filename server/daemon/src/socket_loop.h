// svc-server's socket thread: reads requests off the ROUTER, serves the quick ones itself
// (request_cost.h) and hands the slow ones to RequestWorkers, sends every reply, and keeps
// each client's requests in order (ClientQueues). A make, render or big step of one client
// therefore never holds up the quick requests of another.
#pragma once

#include <spdlog/logger.h>

#include <csignal>
#include <memory>
#include <vector>
#include <zmq.hpp>

#include "client_queues.h"
#include "incoming.h"
#include "request_workers.h"
#include "svc/daemon/server_core.h"

namespace svc::daemon {

class SocketLoop {
 public:
  SocketLoop(zmq::socket_t& router, ServerCore& core, int workers,
             std::shared_ptr<spdlog::logger> log);

  // Serves until `stop` becomes non-zero (a signal handler sets it), then finishes the
  // requests in hand, sends their replies and returns.
  void run(const volatile std::sig_atomic_t& stop);

  // Slow requests waiting for a worker thread; any thread may ask.
  std::size_t worker_queue_depth() const { return workers_.waiting(); }

 private:
  bool receive(Incoming& in, bool wait);
  void arrive(Incoming in);
  // Serves `in` of a client with nothing in progress; true when it went to a worker.
  bool dispatch(Incoming& in);
  void collect();
  void finish(Incoming& done);
  void send(const Incoming& in, zmq::message_t& payload);
  void send(const Incoming& in, Reply& reply);

  zmq::socket_t& router_;
  ServerCore& core_;
  std::shared_ptr<spdlog::logger> log_;
  RequestWorkers workers_;
  ClientQueues queues_;
  int in_progress_ = 0;  // jobs posted and not collected, housekeeping included
  bool housekeeping_posted_ = false;
  bool stopping_ = false;
  v1::Request request_;  // the socket thread's, reused
  Reply reply_;
  std::vector<RequestWorkers::Done> done_;
};

}  // namespace svc::daemon
