// svc-server: serves the simulator over ZeroMQ (ROUTER) with protocol v1.
#include <google/protobuf/stubs/logging.h>
#include <malloc.h>
#include <spdlog/sinks/stdout_color_sinks.h>
#include <spdlog/spdlog.h>

#include <CLI/CLI.hpp>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>
#include <string>
#include <thread>
#include <vector>
#include <zmq.hpp>

#include "svc/curve/keys.h"
#include "svc/daemon/curve_auth.h"
#include "svc/daemon/server_core.h"

namespace {

volatile std::sig_atomic_t g_stop_signal = 0;
std::shared_ptr<spdlog::logger> g_log;
void on_signal(int sig) {
  g_stop_signal = sig;
}

// libprotobuf reports each bad string a client sends (e.g. invalid UTF-8) on stderr; the
// client already gets an Error for it, so the log only gets it at debug level.
void protobuf_log(google::protobuf::LogLevel level, const char* file, int line,
                  const std::string& message) {
  if (!g_log) return;
  const auto lvl =
      level >= google::protobuf::LOGLEVEL_FATAL ? spdlog::level::critical : spdlog::level::debug;
  g_log->log(lvl, "libprotobuf {}:{}: {}", file, line, message);
}

// Written to a temporary name and renamed, so a reader never sees half an endpoint.
void write_endpoint_file(const std::string& path, const std::string& endpoint) {
  const std::string tmp = path + ".tmp";
  {
    std::ofstream out(tmp, std::ios::trunc);
    out << endpoint << "\n";
  }
  std::filesystem::rename(tmp, path);
}

// One request as the ROUTER hands it over: [routing id][payload] from a DEALER, or
// [routing id][empty][payload] from a REQ socket. The reply mirrors the envelope.
struct Incoming {
  std::vector<zmq::message_t> frames;
  bool has_delimiter() const { return frames.size() >= 3 && frames[1].size() == 0; }
};

// Waits for the next message at most the socket's ZMQ_RCVTIMEO (a blocking receive: one wait,
// no poll before it); false when none came.
bool receive(zmq::socket_t& socket, Incoming& in) {
  in.frames.clear();
  for (;;) {
    zmq::message_t frame;
    if (!socket.recv(frame)) return !in.frames.empty();
    const bool more = frame.more();
    in.frames.push_back(std::move(frame));
    if (!more) return true;
  }
}

void reply(zmq::socket_t& socket, Incoming& in, const svc::v1::Response& response) {
  const std::size_t size = response.ByteSizeLong();
  zmq::message_t payload(size);
  response.SerializeWithCachedSizesToArray(static_cast<std::uint8_t*>(payload.data()));
  // A client that went away or stopped reading loses its reply; the server never blocks on it.
  socket.send(in.frames[0], zmq::send_flags::sndmore | zmq::send_flags::dontwait);
  if (in.has_delimiter()) {
    socket.send(zmq::message_t(), zmq::send_flags::sndmore | zmq::send_flags::dontwait);
  }
  socket.send(payload, zmq::send_flags::dontwait);
}

}  // namespace

int main(int argc, char** argv) {
  svc::daemon::Limits limits;
  std::string bind = "tcp://127.0.0.1:5555";
  std::string log_level = "info";
  std::string endpoint_file;
  int threads = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));

  CLI::App app{"svc-server: the smart vacuum cleaner environment over ZeroMQ (protocol v1)"};
  app.set_version_flag("--version", std::string(svc::daemon::server_version()));
  app.add_option("--bind", bind,
                 "ZeroMQ endpoint to bind; loopback by default, name another address to serve "
                 "a network (a port of * picks a free one)")
      ->capture_default_str();
  app.add_option("--log-level", log_level, "trace, debug, info, warn, error, critical or off")
      ->capture_default_str()
      ->check(CLI::IsMember({"trace", "debug", "info", "warn", "error", "critical", "off"}));
  app.add_option("--max-copies-total", limits.max_copies_total,
                 "environment copies across all handles of all clients")
      ->capture_default_str();
  app.add_option("--max-copies-per-handle", limits.max_copies_per_handle,
                 "environment copies in one handle")
      ->capture_default_str();
  app.add_option("--max-grid-side", limits.max_grid_side, "largest height or width, in cells")
      ->capture_default_str();
  app.add_option("--max-cells-total", limits.max_cells_total,
                 "cells (copies x height x width) across all handles: bounds memory")
      ->capture_default_str();
  app.add_option("--max-message-bytes", limits.max_message_bytes,
                 "largest request; ZeroMQ drops peers sending more (ZMQ_MAXMSGSIZE)")
      ->capture_default_str();
  app.add_option("--idle-timeout", limits.idle_timeout_s,
                 "seconds after which an unused handle is closed (0: never)")
      ->capture_default_str();
  app.add_option("--threads", threads, "threads stepping large batches, counting the main one")
      ->capture_default_str()
      ->check(CLI::Range(1, 256));
  app.add_option("--endpoint-file", endpoint_file,
                 "write the bound endpoint to this file once serving (for tools and tests)");
  std::string curve_key_file, curve_authorized_file;
  auto* curve_key_option =
      app.add_option("--curve-secret-key", curve_key_file,
                     "CurveZMQ: this server's key pair file (from `svc-server keygen`); only "
                     "clients listed in --curve-authorized-keys get in");
  auto* curve_authorized_option =
      app.add_option("--curve-authorized-keys", curve_authorized_file,
                     "CurveZMQ: file of the client public keys let in, one Z85 key a line");
  curve_key_option->needs(curve_authorized_option);
  curve_authorized_option->needs(curve_key_option);
  std::string keygen_prefix = "svc";
  auto* keygen = app.add_subcommand(
      "keygen", "write a CurveZMQ key pair to PREFIX.key (owner-only) and PREFIX.pub, and exit");
  keygen->add_option("--out", keygen_prefix, "file name prefix")->capture_default_str();
  CLI11_PARSE(app, argc, argv);

  if (*keygen) {
    try {
      const svc::CurveKeyPair pair = svc::generate_curve_key_pair();
      svc::write_curve_key_files(keygen_prefix, pair);
      std::printf("wrote %s.key (keep it secret) and %s.pub: public key %s\n",
                  keygen_prefix.c_str(), keygen_prefix.c_str(), pair.public_key.c_str());
      return 0;
    } catch (const std::exception& e) {
      std::fprintf(stderr, "svc-server keygen: %s\n", e.what());
      return 1;
    }
  }

  auto log = spdlog::stderr_color_mt("svc-server");
  log->set_level(spdlog::level::from_str(log_level));
  log->set_pattern("%Y-%m-%dT%H:%M:%S.%e %^%l%$ %v");
  g_log = log;
  google::protobuf::SetLogHandler(protobuf_log);

  // A step reply of many copies is hundreds of KiB; by default glibc hands such a buffer back
  // to the kernel when it is freed and page-faults it in again on the next step, which costs
  // more than the step itself. Keep freed memory for reuse instead; it goes back to the
  // system when copies are closed or reaped (malloc_trim below).
  mallopt(M_MMAP_THRESHOLD, 64 << 20);
  mallopt(M_TRIM_THRESHOLD, 256 << 20);

  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);

  try {
    zmq::context_t context(1);
    // Before the socket: the ZAP handler must be there for its first handshake, and it must
    // outlive the socket.
    std::unique_ptr<svc::daemon::CurveAuth> curve;
    std::string curve_secret;
    if (!curve_key_file.empty()) {
      curve_secret = svc::read_curve_key_pair(curve_key_file).secret_key;
      auto authorized = svc::read_curve_authorized_keys(curve_authorized_file);
      log->info("curve: {} authorized client keys from {}", authorized.size(),
                curve_authorized_file);
      curve = std::make_unique<svc::daemon::CurveAuth>(context, std::move(authorized), log);
    }
    zmq::socket_t router(context, zmq::socket_type::router);
    if (curve) curve->secure(router, curve_secret);
    // A client that reconnects with its routing id (Lazy Pirate) takes over its old identity,
    // and with it its handles.
    router.set(zmq::sockopt::router_handover, 1);
    router.set(zmq::sockopt::maxmsgsize, static_cast<std::int64_t>(limits.max_message_bytes));
    router.set(zmq::sockopt::linger, 1000);
    router.bind(bind);
    const std::string endpoint = router.get(zmq::sockopt::last_endpoint);

    svc::daemon::ServerCore core(limits, threads, log);
    log->info(
        "svc-server {} serving protocol v{} on {} ({} threads); limits: {} copies total, {} per "
        "handle, grid side {}, {} cells total, message {} bytes, idle timeout {} s",
        svc::daemon::server_version(), static_cast<int>(svc::v1::PROTOCOL_VERSION_CURRENT),
        endpoint, threads, limits.max_copies_total, limits.max_copies_per_handle,
        limits.max_grid_side, limits.max_cells_total, limits.max_message_bytes,
        limits.idle_timeout_s);
    if (!endpoint_file.empty()) write_endpoint_file(endpoint_file, endpoint);

    // Reaping is checked often enough that a handle outlives its timeout by at most ~10 %.
    const auto reap_every = std::chrono::milliseconds(
        std::clamp<std::int64_t>(std::int64_t{limits.idle_timeout_s} * 100, 100, 1000));
    auto next_reap = svc::daemon::Clock::now() + reap_every;
    Incoming in;
    std::uint64_t copies_before_trim = 0;
    router.set(zmq::sockopt::rcvtimeo, static_cast<int>(reap_every.count()));
    while (!g_stop_signal) {
      try {
        // A bounded burst, so reaping, trimming and signals are still looked at under load.
        for (int burst = 0; burst < 256 && !g_stop_signal &&
                            svc::daemon::Clock::now() < next_reap && receive(router, in);
             ++burst) {
          if (in.frames.size() < 2) continue;  // no payload: nothing to answer
          const std::size_t payload_frames = in.frames.size() - (in.has_delimiter() ? 2 : 1);
          const zmq::message_t& client = in.frames[0];
          const std::string_view client_id(static_cast<const char*>(client.data()), client.size());
          if (payload_frames != 1) {
            reply(router, in,
                  core.refuse(client_id, svc::v1::Error::INVALID_ARGUMENT,
                              "expected one Request per message, got " +
                                  std::to_string(payload_frames) + " frames"));
            continue;
          }
          const zmq::message_t& payload = in.frames.back();
          reply(router, in,
                core.serve(client_id, {static_cast<const char*>(payload.data()), payload.size()}));
        }
      } catch (const zmq::error_t& e) {
        if (e.num() != EINTR) throw;
      }
      const auto now = svc::daemon::Clock::now();
      if (now >= next_reap) {
        core.reap_idle(now);
        next_reap = now + reap_every;
      }
      if (core.handles().copies_total() < copies_before_trim) malloc_trim(0);
      copies_before_trim = core.handles().copies_total();
    }
    log->info("signal {} received: stopping after {} requests ({} refused), {} handles open",
              static_cast<int>(g_stop_signal), core.requests_served(), core.requests_refused(),
              core.handles().size());
  } catch (const std::exception& e) {
    log->critical("cannot serve on {}: {}", bind, e.what());
    return 1;
  }
  if (!endpoint_file.empty()) std::remove(endpoint_file.c_str());
  return 0;
}
