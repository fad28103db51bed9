#include "curve_auth.h"

#include <zmq.h>

#include <cstring>
#include <vector>

namespace svc::daemon {
namespace {

constexpr const char* kZapEndpoint = "inproc://zeromq.zap.01";
constexpr const char* kMonitorEndpoint = "inproc://svc-server-handshakes";

std::string z85(const zmq::message_t& key) {
  if (key.size() != 32) return "";
  char text[41];
  zmq_z85_encode(text, static_cast<const std::uint8_t*>(key.data()), 32);
  return text;
}

std::string as_string(const zmq::message_t& m) {
  return {static_cast<const char*>(m.data()), m.size()};
}

}  // namespace

CurveAuth::CurveAuth(zmq::context_t& context, std::set<std::string> authorized_keys,
                     std::shared_ptr<spdlog::logger> log)
    : context_(context), authorized_(std::move(authorized_keys)), log_(std::move(log)) {
  // Bound here, before the server's socket exists, so that no handshake finds no handler.
  auto zap = std::make_shared<zmq::socket_t>(context_, zmq::socket_type::rep);
  zap->set(zmq::sockopt::linger, 0);
  zap->bind(kZapEndpoint);
  zap_thread_ = std::thread([this, zap] { serve_zap(*zap); });
}

CurveAuth::~CurveAuth() {
  stop_ = true;
  if (zap_thread_.joinable()) zap_thread_.join();
  if (monitor_thread_.joinable()) monitor_thread_.join();
}

void CurveAuth::secure(zmq::socket_t& socket, const std::string& secret_key) {
  socket.set(zmq::sockopt::curve_server, 1);
  socket.set(zmq::sockopt::curve_secretkey, secret_key);
  socket.set(zmq::sockopt::zap_domain, std::string("svc"));
  if (zmq_socket_monitor(socket.handle(), kMonitorEndpoint,
                         ZMQ_EVENT_HANDSHAKE_FAILED_NO_DETAIL |
                             ZMQ_EVENT_HANDSHAKE_FAILED_PROTOCOL |
                             ZMQ_EVENT_HANDSHAKE_FAILED_AUTH) != 0) {
    log_->warn("curve: cannot watch handshakes; failed ones will not be logged");
    return;
  }
  auto monitor = std::make_shared<zmq::socket_t>(context_, zmq::socket_type::pair);
  monitor->set(zmq::sockopt::linger, 0);
  monitor->connect(kMonitorEndpoint);
  monitor_thread_ = std::thread([this, monitor] { watch_handshakes(*monitor); });
}

void CurveAuth::serve_zap(zmq::socket_t& zap) {
  zmq::pollitem_t items[] = {{zap.handle(), 0, ZMQ_POLLIN, 0}};
  while (!stop_) {
    zmq::poll(items, 1, std::chrono::milliseconds(100));
    if (!(items[0].revents & ZMQ_POLLIN)) continue;
    // ZAP 1.0 (RFC 27): version, request id, domain, address, identity, mechanism,
    // credentials...
    std::vector<zmq::message_t> frames;
    for (;;) {
      zmq::message_t frame;
      if (!zap.recv(frame, zmq::recv_flags::dontwait)) break;
      const bool more = frame.more();
      frames.push_back(std::move(frame));
      if (!more) break;
    }
    if (frames.size() < 6) continue;
    const std::string address = as_string(frames[3]);
    const std::string mechanism = as_string(frames[5]);
    const std::string key = frames.size() > 6 ? z85(frames[6]) : "";
    const bool ok = mechanism == "CURVE" && authorized_.count(key) > 0;
    if (ok) {
      log_->info("curve: client {} with key {} authorized", address, key);
    } else {
      log_->warn("curve: refused client {} ({}): {}", address, mechanism,
                 key.empty() ? "no CURVE key" : "key " + key + " is not authorized");
    }
    const std::string code = ok ? "200" : "400";
    const std::string text = ok ? "OK" : "key not authorized";
    zap.send(frames[0], zmq::send_flags::sndmore);
    zap.send(frames[1], zmq::send_flags::sndmore);
    zap.send(zmq::buffer(code), zmq::send_flags::sndmore);
    zap.send(zmq::buffer(text), zmq::send_flags::sndmore);
    zap.send(zmq::buffer(ok ? key : std::string()), zmq::send_flags::sndmore);
    zap.send(zmq::message_t(), zmq::send_flags::none);
  }
}

void CurveAuth::watch_handshakes(zmq::socket_t& monitor) {
  zmq::pollitem_t items[] = {{monitor.handle(), 0, ZMQ_POLLIN, 0}};
  while (!stop_) {
    zmq::poll(items, 1, std::chrono::milliseconds(100));
    if (!(items[0].revents & ZMQ_POLLIN)) continue;
    zmq::message_t event, address;
    if (!monitor.recv(event, zmq::recv_flags::dontwait)) continue;
    if (!event.more() || !monitor.recv(address, zmq::recv_flags::dontwait)) continue;
    std::uint16_t id = 0;
    std::memcpy(&id, event.data(), sizeof id);
    const char* why = id == ZMQ_EVENT_HANDSHAKE_FAILED_AUTH
                          ? "its key is not authorized"
                          : "no CurveZMQ handshake (a plaintext client, or the wrong server key)";
    log_->warn("curve: refused a connection from {}: {}", as_string(address), why);
  }
}

}  // namespace svc::daemon
