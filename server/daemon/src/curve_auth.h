// CurveZMQ for svc-server: the socket is a CURVE server with the server's secret key, and a
// ZAP handler lets in only clients whose public key is in the authorized-keys file. Refusals
// are logged: unknown keys by the ZAP handler, plaintext clients and wrong server keys by a
// monitor of the socket's failed handshakes.
#pragma once

#include <spdlog/logger.h>

#include <atomic>
#include <memory>
#include <set>
#include <string>
#include <thread>
#include <zmq.hpp>

namespace svc::daemon {

class CurveAuth {
 public:
  // Starts the ZAP handler in `context`; call before the socket binds.
  CurveAuth(zmq::context_t& context, std::set<std::string> authorized_keys,
            std::shared_ptr<spdlog::logger> log);
  ~CurveAuth();
  CurveAuth(const CurveAuth&) = delete;
  CurveAuth& operator=(const CurveAuth&) = delete;

  // Makes `socket` a CURVE server with `secret_key` (Z85) and watches its handshakes.
  void secure(zmq::socket_t& socket, const std::string& secret_key);

 private:
  // The threads' loops, until stop_: ZAP requests answered on `zap`, failed handshakes read
  // off `monitor`.
  void serve_zap(zmq::socket_t& zap);
  void watch_handshakes(zmq::socket_t& monitor);

  zmq::context_t& context_;
  std::set<std::string> authorized_;
  std::shared_ptr<spdlog::logger> log_;
  std::atomic<bool> stop_{false};
  std::thread zap_thread_, monitor_thread_;
};

}  // namespace svc::daemon
