// svc-server: serves the simulator over ZeroMQ (ROUTER) with protocol v1.
#include <google/protobuf/stubs/logging.h>
#include <malloc.h>
#include <pthread.h>
#include <spdlog/sinks/stdout_color_sinks.h>
#include <spdlog/spdlog.h>

#include <CLI/CLI.hpp>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>
#include <string>
#include <thread>
#include <zmq.hpp>

#include "curve_auth.h"
#include "metrics_server.h"
#include "socket_loop.h"
#include "svc/curve/keys.h"
#include "svc/daemon/metrics_page.h"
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

}  // namespace

int main(int argc, char** argv) {
  const double started =
      std::chrono::duration<double>(std::chrono::system_clock::now().time_since_epoch()).count();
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
                 "cells (copies x height x width) across all handles")
      ->capture_default_str();
  app.add_option("--max-memory-total", limits.max_memory_total,
                 "bytes the copies of all handles may hold, as each make is charged (a unit "
                 "such as 512MiB or 8GiB may follow the number)")
      ->capture_default_str()
      ->transform(CLI::AsSizeValue(false));
  app.add_option("--max-message-bytes", limits.max_message_bytes,
                 "largest request; ZeroMQ drops peers sending more (ZMQ_MAXMSGSIZE)")
      ->capture_default_str();
  app.add_option("--idle-timeout", limits.idle_timeout_s,
                 "seconds after which an unused handle is closed (0: never)")
      ->capture_default_str();
  app.add_option("--threads", threads,
                 "threads stepping large batches (counting the one serving the request) and "
                 "threads serving slow requests (make, reset, render, close, big steps)")
      ->capture_default_str()
      ->check(CLI::Range(1, 256));
  app.add_option("--endpoint-file", endpoint_file,
                 "write the bound endpoint to this file once serving (for tools and tests)");
  std::string metrics_address, metrics_endpoint_file;
  app.add_option("--metrics", metrics_address,
                 "serve Prometheus metrics over HTTP at HOST:PORT/metrics (PORT alone: "
                 "loopback; name another address to serve a network; port 0 picks a free one); "
                 "off by default");
  app.add_option("--metrics-endpoint-file", metrics_endpoint_file,
                 "write the metrics' bound HOST:PORT to this file once serving (for tools and "
                 "tests)")
      ->needs("--metrics");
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
  // system when copies are closed or reaped (RequestWorkers trims the heap).
  mallopt(M_MMAP_THRESHOLD, 64 << 20);
  mallopt(M_TRIM_THRESHOLD, 256 << 20);

  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
  // Every thread started from here on (ZeroMQ's, the ZAP handler, steppers, workers) keeps
  // SIGINT and SIGTERM blocked, so they interrupt the socket thread, which is the one that
  // stops the server.
  sigset_t stop_signals;
  sigemptyset(&stop_signals);
  sigaddset(&stop_signals, SIGINT);
  sigaddset(&stop_signals, SIGTERM);
  pthread_sigmask(SIG_BLOCK, &stop_signals, nullptr);

  try {
    // Two I/O threads: a client receiving megabytes of batch does not hold up the small
    // messages of another on the same thread.
    zmq::context_t context(2);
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
    if (!metrics_address.empty()) core.count_metrics();
    svc::daemon::SocketLoop loop(router, core, threads, log);
    // Started with the stop signals still blocked, as every thread but the socket loop's.
    std::unique_ptr<svc::daemon::MetricsServer> metrics;
    if (!metrics_address.empty()) {
      try {
        metrics = std::make_unique<svc::daemon::MetricsServer>(
            metrics_address,
            [&core, &loop, &limits, started] {
              svc::daemon::ServerGauges g;
              g.clients = core.handles().clients();
              g.handles = core.handles().size();
              g.copies = core.handles().copies_total();
              const svc::daemon::Footprint in_use = core.handles().in_use();
              g.cells = in_use.cells;
              g.memory_bytes = in_use.bytes;
              g.worker_queue_depth = loop.worker_queue_depth();
              g.max_copies_total = limits.max_copies_total;
              g.max_cells_total = limits.max_cells_total;
              g.max_memory_total = limits.max_memory_total;
              g.start_time_seconds = started;
              svc::daemon::read_process_gauges(g);
              return svc::daemon::metrics_page(*core.metrics(), g);
            },
            log);
      } catch (const std::exception& e) {
        log->critical("cannot serve metrics: {}", e.what());
        return 1;
      }
      log->info("metrics on http://{}/metrics", metrics->address());
      if (!metrics_endpoint_file.empty()) {
        write_endpoint_file(metrics_endpoint_file, metrics->address());
      }
    }
    pthread_sigmask(SIG_UNBLOCK, &stop_signals, nullptr);
    log->info(
        "svc-server {} serving protocol v{} on {} ({} threads); limits: {} copies total, {} per "
        "handle, grid side {}, {} cells total, {} bytes of copies total, message {} bytes, idle "
        "timeout {} s",
        svc::daemon::server_version(), static_cast<int>(svc::v1::PROTOCOL_VERSION_CURRENT),
        endpoint, threads, limits.max_copies_total, limits.max_copies_per_handle,
        limits.max_grid_side, limits.max_cells_total, limits.max_memory_total,
        limits.max_message_bytes, limits.idle_timeout_s);
    if (!endpoint_file.empty()) write_endpoint_file(endpoint_file, endpoint);

    loop.run(g_stop_signal);
    log->info("signal {} received: stopping after {} requests ({} refused), {} handles open",
              static_cast<int>(g_stop_signal), core.requests_served(), core.requests_refused(),
              core.handles().size());
  } catch (const std::exception& e) {
    log->critical("cannot serve on {}: {}", bind, e.what());
    return 1;
  }
  if (!endpoint_file.empty()) std::remove(endpoint_file.c_str());
  if (!metrics_endpoint_file.empty()) std::remove(metrics_endpoint_file.c_str());
  return 0;
}
