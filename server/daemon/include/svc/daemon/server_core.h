// The whole of svc-server but the socket: decodes one request of one client, serves it and
// gives back the response. No input a client can send makes it throw or crash; everything
// it refuses is a Response.error. The socket loop, tests and fuzzers all drive it the same
// way: a request in, with the identity of the client that sent it, and a Reply out.
//
// Several threads may serve at once, each into its own Reply, as long as each client's
// requests are served one at a time and in order (the socket loop's ClientQueues see to
// that): the handle table is locked, and only its owner's requests touch a handle's copies.
#pragma once

#include <spdlog/logger.h>

#include <atomic>
#include <chrono>
#include <cstdint>
#include <memory>
#include <string>
#include <string_view>

#include "svc/daemon/handle_table.h"
#include "svc/daemon/limits.h"
#include "svc/daemon/reply.h"
#include "svc/daemon/request_metrics.h"
#include "svc/daemon/worker_pool.h"
#include "svc/v1/svc.pb.h"

namespace svc::daemon {

// The release this server reports in its hello.
std::string_view server_version();

// For the log: a client by the first bytes of its routing id in hex, a request by its kind.
std::string client_tag(std::string_view client);
std::string_view kind_name(const v1::Request& request);

class ServerCore {
 public:
  // `threads` (counting the caller) step large batches; a null logger logs nowhere.
  ServerCore(Limits limits, int threads, std::shared_ptr<spdlog::logger> logger);
  ServerCore(const ServerCore&) = delete;
  ServerCore& operator=(const ServerCore&) = delete;

  // Reads `bytes` as one serialized Request; false when they are not one (then refuse() it
  // with unreadable()).
  static bool parse(std::string_view bytes, v1::Request& request);
  static std::string unreadable(std::size_t bytes);
  // The request_id of serialized Request bytes without reading the rest; 0 when there is none.
  static std::uint64_t request_id_of(std::string_view bytes);

  // Serves `request` of `client` into `reply`.
  void serve(std::string_view client, const v1::Request& request, Reply& reply,
             Clock::time_point now = Clock::now());

  // An error response for a message that is not served at all (bytes that are not a Request,
  // a multipart message of the wrong shape, a client with too many requests waiting), counted
  // and logged as a refusal; it carries `request_id`, 0 when the message could not be read.
  void refuse(std::string_view client, v1::Error::Code code, const std::string& message,
              Reply& reply, std::uint64_t request_id = 0);

  // Parse, serve and serialize, on one Reply the core keeps: for tests and fuzzers, which
  // call it from one thread.
  std::string handle(std::string_view client, std::string_view request,
                     Clock::time_point now = Clock::now());

  // Roughly how long serving `request` of `client` takes (request_cost.h). Call it while
  // none of the client's requests is being served. Never throws.
  std::uint64_t cost_ns(std::string_view client, const v1::Request& request) const;

  // Closes, and logs, the handles idle longer than Limits::idle_timeout_s; returns how many.
  // Their copies are freed on the calling thread.
  int reap_idle(Clock::time_point now = Clock::now());

  // Counts every request from now on (`--metrics`); off, serving counts nothing. Call it
  // before serving starts.
  void count_metrics() { metrics_ = std::make_unique<RequestMetrics>(); }
  // nullptr unless counted.
  const RequestMetrics* metrics() const { return metrics_.get(); }

  const Limits& limits() const { return limits_; }
  const HandleTable& handles() const { return handles_; }
  std::uint64_t requests_served() const { return requests_; }
  std::uint64_t requests_refused() const { return refused_; }

 private:
  // Each returns the handle it used, to be touched again when the request ends.
  std::shared_ptr<Handle> dispatch(std::string_view client, const v1::Request& request,
                                   Reply& reply, Clock::time_point now);
  void hello(std::string_view client, const v1::HelloRequest& req, Reply& reply);
  void make(std::string_view client, const v1::MakeRequest& req, Reply& reply,
            Clock::time_point now);
  std::shared_ptr<Handle> reset(std::string_view client, const v1::ResetRequest& req, Reply& reply,
                                Clock::time_point now);
  std::shared_ptr<Handle> step(std::string_view client, const v1::StepRequest& req, Reply& reply,
                               Clock::time_point now);
  std::shared_ptr<Handle> render(std::string_view client, const v1::RenderRequest& req,
                                 Reply& reply, Clock::time_point now);
  void close(std::string_view client, const v1::CloseRequest& req, Reply& reply);
  void fail(std::string_view client, std::string_view kind, std::uint64_t request_id,
            v1::Error::Code code, const std::string& field, const std::string& message,
            Reply& reply);

  Limits limits_;
  WorkerPool pool_;
  std::shared_ptr<spdlog::logger> log_;
  HandleTable handles_;
  std::atomic<std::uint64_t> requests_{0}, refused_{0};
  std::unique_ptr<RequestMetrics> metrics_;
  // handle()'s.
  v1::Request request_;
  Reply reply_;
};

}  // namespace svc::daemon
