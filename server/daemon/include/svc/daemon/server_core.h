// The whole of svc-server but the socket: decodes one request of one client, serves it and
// gives back the response. No input a client can send makes it throw or crash; everything
// it refuses is a Response.error. The socket loop, tests and fuzzers all drive it the same
// way: bytes in, with the identity of the client that sent them, and a response out.
#pragma once

#include <spdlog/logger.h>

#include <chrono>
#include <cstdint>
#include <memory>
#include <string>
#include <string_view>

#include "svc/daemon/handle_table.h"
#include "svc/daemon/limits.h"
#include "svc/daemon/worker_pool.h"
#include "svc/v1/svc.pb.h"

namespace svc::daemon {

// The release this server reports in its hello.
std::string_view server_version();

class ServerCore {
 public:
  // `threads` (counting the caller) step large batches; a null logger logs nowhere.
  ServerCore(Limits limits, int threads, std::shared_ptr<spdlog::logger> logger);
  ~ServerCore();
  ServerCore(const ServerCore&) = delete;
  ServerCore& operator=(const ServerCore&) = delete;

  // Serves the serialized Request `request` of `client`. The response stays valid until the
  // next call; its buffers are reused from call to call.
  const v1::Response& serve(std::string_view client, std::string_view request,
                            Clock::time_point now = Clock::now());

  // serve(), serialized.
  std::string handle(std::string_view client, std::string_view request,
                     Clock::time_point now = Clock::now());

  // An error response for a message that could not be read as one request at all (e.g. a
  // multipart message of the wrong shape), counted and logged as a refusal.
  const v1::Response& refuse(std::string_view client, v1::Error::Code code,
                             const std::string& message);

  // Closes, and logs, the handles idle longer than Limits::idle_timeout_s; returns how many.
  int reap_idle(Clock::time_point now = Clock::now());

  const Limits& limits() const { return limits_; }
  const HandleTable& handles() const { return handles_; }
  std::uint64_t requests_served() const { return requests_; }
  std::uint64_t requests_refused() const { return refused_; }

 private:
  void dispatch(std::string_view client, Clock::time_point now);
  void hello(std::string_view client, const v1::HelloRequest& req);
  void make(std::string_view client, const v1::MakeRequest& req, Clock::time_point now);
  void reset(std::string_view client, const v1::ResetRequest& req, Clock::time_point now);
  void step(std::string_view client, const v1::StepRequest& req, Clock::time_point now);
  void render(std::string_view client, const v1::RenderRequest& req, Clock::time_point now);
  void close(std::string_view client, const v1::CloseRequest& req);
  void fail(std::string_view client, v1::Error::Code code, const std::string& field,
            const std::string& message);
  void reclaim_lent_messages();

  Limits limits_;
  WorkerPool pool_;
  std::shared_ptr<spdlog::logger> log_;
  HandleTable handles_;
  v1::Request request_;
  v1::Response response_;
  // Lent to response_ while it holds a step result, so that a warm step allocates nothing.
  std::unique_ptr<v1::StepResponse> step_result_;
  std::uint64_t requests_ = 0, refused_ = 0;
};

}  // namespace svc::daemon
