// svc-server: serves the simulator over ZeroMQ (ROUTER) with protocol v1.
#include <google/protobuf/stubs/logging.h>
#include <malloc.h>
#include <pthread.h>
#include <spdlog/sinks/stdout_color_sinks.h>
#include <spdlog/spdlog.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>
#include <optional>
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

double seconds_since_epoch() {
  return std::chrono::duration<double>(std::chrono::system_clock::now().time_since_epoch()).count();
}

struct Options {
  svc::daemon::Limits limits;
  std::string bind = "tcp://127.0.0.1:5555";
  std::string log_level = "info";
  std::string endpoint_file;
  int threads = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  std::string metrics_address, metrics_endpoint_file;
  std::string curve_key_file, curve_authorized_file;
  bool keygen = false;  // the `keygen` subcommand, which writes keys instead of serving
  std::string keygen_prefix = "svc";
};

// An exit code when the command line is not one to act on: --help, --version or a mistake
// (CLI11 has said so).
std::optional<int> parse_flags(int argc, char** argv, Options& o) {
  CLI::App app{"svc-server: the smart vacuum cleaner environment over ZeroMQ (protocol v1)"};
  app.set_version_flag("--version", std::string(svc::daemon::server_version()));
  app.add_option("--bind", o.bind,
                 "ZeroMQ endpoint to bind; loopback by default, name another address to serve "
                 "a network (a port of * picks a free one)")
      ->capture_default_str();
  app.add_option("--log-level", o.log_level, "trace, debug, info, warn, error, critical or off")
      ->capture_default_str()
      ->check(CLI::IsMember({"trace", "debug", "info", "warn", "error", "critical", "off"}));
  app.add_option("--max-copies-total", o.limits.max_copies_total,
                 "environment copies across all handles of all clients")
      ->capture_default_str();
  app.add_option("--max-copies-per-handle", o.limits.max_copies_per_handle,
                 "environment copies in one handle")
      ->capture_default_str();
  app.add_option("--max-grid-side", o.limits.max_grid_side, "largest height or width, in cells")
      ->capture_default_str();
  app.add_option("--max-cells-total", o.limits.max_cells_total,
                 "cells (copies x height x width) across all handles")
      ->capture_default_str();
  app.add_option("--max-memory-total", o.limits.max_memory_total,
                 "bytes the copies of all handles may hold, as each make is charged (a unit "
                 "such as 512MiB or 8GiB may follow the number)")
      ->capture_default_str()
      ->transform(CLI::AsSizeValue(false));
  app.add_option("--max-message-bytes", o.limits.max_message_bytes,
                 "largest request; ZeroMQ drops peers sending more (ZMQ_MAXMSGSIZE)")
      ->capture_default_str();
  app.add_option("--idle-timeout", o.limits.idle_timeout_s,
                 "seconds after which an unused handle is closed (0: never)")
      ->capture_default_str();
  app.add_option("--threads", o.threads,
                 "threads stepping large batches (counting the one serving the request) and "
                 "threads serving slow requests (make, reset, render, close, big steps)")
      ->capture_default_str()
      ->check(CLI::Range(1, 256));
  app.add_option("--endpoint-file", o.endpoint_file,
                 "write the bound endpoint to this file once serving (for tools and tests)");
  app.add_option("--metrics", o.metrics_address,
                 "serve Prometheus metrics over HTTP at HOST:PORT/metrics (PORT alone: "
                 "loopback; name another address to serve a network; port 0 picks a free one); "
                 "off by default");
  app.add_option("--metrics-endpoint-file", o.metrics_endpoint_file,
                 "write the metrics' bound HOST:PORT to this file once serving (for tools and "
                 "tests)")
      ->needs("--metrics");
  auto* curve_key_option =
      app.add_option("--curve-secret-key", o.curve_key_file,
                     "CurveZMQ: this server's key pair file (from `svc-server keygen`); only "
                     "clients listed in --curve-authorized-keys get in");
  auto* curve_authorized_option =
      app.add_option("--curve-authorized-keys", o.curve_authorized_file,
                     "CurveZMQ: file of the client public keys let in, one Z85 key a line");
  curve_key_option->needs(curve_authorized_option);
  curve_authorized_option->needs(curve_key_option);
  auto* keygen = app.add_subcommand(
      "keygen", "write a CurveZMQ key pair to PREFIX.key (owner-only) and PREFIX.pub, and exit");
  keygen->add_option("--out", o.keygen_prefix, "file name prefix")->capture_default_str();
  // CLI11_PARSE, but in a function that does not return the exit code when all is well.
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  }
  o.keygen = static_cast<bool>(*keygen);
  return std::nullopt;
}

// `svc-server keygen`: returns the exit code.
int run_keygen(const std::string& prefix) {
  try {
    const svc::CurveKeyPair pair = svc::generate_curve_key_pair();
    svc::write_curve_key_files(prefix, pair);
    std::printf("wrote %s.key (keep it secret) and %s.pub: public key %s\n", prefix.c_str(),
                prefix.c_str(), pair.public_key.c_str());
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "svc-server keygen: %s\n", e.what());
    return 1;
  }
}

std::shared_ptr<spdlog::logger> start_logging(const std::string& level) {
  auto log = spdlog::stderr_color_mt("svc-server");
  log->set_level(spdlog::level::from_str(level));
  log->set_pattern("%Y-%m-%dT%H:%M:%S.%e %^%l%$ %v");
  g_log = log;
  google::protobuf::SetLogHandler(protobuf_log);
  return log;
}

// A step reply of many copies is hundreds of KiB; by default glibc hands such a buffer back
// to the kernel when it is freed and page-faults it in again on the next step, which costs
// more than the step itself. Keep freed memory for reuse instead; it goes back to the
// system when copies are closed or reaped (RequestWorkers trims the heap).
void keep_freed_memory() {
  mallopt(M_MMAP_THRESHOLD, 64 << 20);
  mallopt(M_TRIM_THRESHOLD, 256 << 20);
}

// Every thread started from here on (ZeroMQ's, the ZAP handler, steppers, workers) keeps
// SIGINT and SIGTERM blocked, so they interrupt the socket thread, which is the one that
// stops the server. Returns the set, for the socket thread to unblock.
sigset_t block_stop_signals() {
  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
  sigset_t stop_signals;
  sigemptyset(&stop_signals);
  sigaddset(&stop_signals, SIGINT);
  sigaddset(&stop_signals, SIGTERM);
  pthread_sigmask(SIG_BLOCK, &stop_signals, nullptr);
  return stop_signals;
}

struct Curve {
  std::unique_ptr<svc::daemon::CurveAuth> auth;  // null without --curve-secret-key
  std::string secret_key;
};

Curve start_curve(zmq::context_t& context, const Options& o,
                  const std::shared_ptr<spdlog::logger>& log) {
  Curve curve;
  if (o.curve_key_file.empty()) return curve;
  curve.secret_key = svc::read_curve_key_pair(o.curve_key_file).secret_key;
  auto authorized = svc::read_curve_authorized_keys(o.curve_authorized_file);
  log->info("curve: {} authorized client keys from {}", authorized.size(), o.curve_authorized_file);
  curve.auth = std::make_unique<svc::daemon::CurveAuth>(context, std::move(authorized), log);
  return curve;
}

zmq::socket_t bind_router(zmq::context_t& context, const Options& o, const Curve& curve) {
  zmq::socket_t router(context, zmq::socket_type::router);
  if (curve.auth) curve.auth->secure(router, curve.secret_key);
  // A client that reconnects with its routing id (Lazy Pirate) takes over its old identity,
  // and with it its handles.
  router.set(zmq::sockopt::router_handover, 1);
  router.set(zmq::sockopt::maxmsgsize, static_cast<std::int64_t>(o.limits.max_message_bytes));
  router.set(zmq::sockopt::linger, 1000);
  router.bind(o.bind);
  return router;
}

// Read on the metrics thread at each scrape.
svc::daemon::ServerGauges gather_gauges(const svc::daemon::ServerCore& core,
                                        const svc::daemon::SocketLoop& loop, double started) {
  const svc::daemon::Limits& limits = core.limits();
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
  return g;
}

// Null when the address cannot be served (logged).
std::unique_ptr<svc::daemon::MetricsServer> start_metrics(
    const Options& o, const svc::daemon::ServerCore& core, const svc::daemon::SocketLoop& loop,
    double started, const std::shared_ptr<spdlog::logger>& log) {
  std::unique_ptr<svc::daemon::MetricsServer> metrics;
  try {
    metrics = std::make_unique<svc::daemon::MetricsServer>(
        o.metrics_address,
        [&core, &loop, started] {
          return svc::daemon::metrics_page(*core.metrics(), gather_gauges(core, loop, started));
        },
        log);
  } catch (const std::exception& e) {
    log->critical("cannot serve metrics: {}", e.what());
    return nullptr;
  }
  log->info("metrics on http://{}/metrics", metrics->address());
  if (!o.metrics_endpoint_file.empty()) {
    write_endpoint_file(o.metrics_endpoint_file, metrics->address());
  }
  return metrics;
}

void log_serving(const Options& o, const std::string& endpoint,
                 const std::shared_ptr<spdlog::logger>& log) {
  const svc::daemon::Limits& limits = o.limits;
  log->info(
      "svc-server {} serving protocol v{} on {} ({} threads); limits: {} copies total, {} per "
      "handle, grid side {}, {} cells total, {} bytes of copies total, message {} bytes, idle "
      "timeout {} s",
      svc::daemon::server_version(), static_cast<int>(svc::v1::PROTOCOL_VERSION_CURRENT), endpoint,
      o.threads, limits.max_copies_total, limits.max_copies_per_handle, limits.max_grid_side,
      limits.max_cells_total, limits.max_memory_total, limits.max_message_bytes,
      limits.idle_timeout_s);
}

// Serves until a stop signal; returns the exit code.
int serve(const Options& o, double started, const sigset_t& stop_signals,
          const std::shared_ptr<spdlog::logger>& log) {
  try {
    // Two I/O threads: a client receiving megabytes of batch does not hold up the small
    // messages of another on the same thread.
    zmq::context_t context(2);
    // Before the socket: the ZAP handler must be there for its first handshake, and it must
    // outlive the socket.
    const Curve curve = start_curve(context, o, log);
    zmq::socket_t router = bind_router(context, o, curve);
    const std::string endpoint = router.get(zmq::sockopt::last_endpoint);

    svc::daemon::ServerCore core(o.limits, o.threads, log);
    if (!o.metrics_address.empty()) core.count_metrics();
    svc::daemon::SocketLoop loop(router, core, o.threads, log);
    // Started with the stop signals still blocked, as every thread but the socket loop's.
    std::unique_ptr<svc::daemon::MetricsServer> metrics;
    if (!o.metrics_address.empty()) {
      metrics = start_metrics(o, core, loop, started, log);
      if (!metrics) return 1;
    }
    pthread_sigmask(SIG_UNBLOCK, &stop_signals, nullptr);
    log_serving(o, endpoint, log);
    if (!o.endpoint_file.empty()) write_endpoint_file(o.endpoint_file, endpoint);

    loop.run(g_stop_signal);
    log->info("signal {} received: stopping after {} requests ({} refused), {} handles open",
              static_cast<int>(g_stop_signal), core.requests_served(), core.requests_refused(),
              core.handles().size());
  } catch (const std::exception& e) {
    log->critical("cannot serve on {}: {}", o.bind, e.what());
    return 1;
  }
  return 0;
}

void remove_endpoint_files(const Options& o) {
  if (!o.endpoint_file.empty()) std::remove(o.endpoint_file.c_str());
  if (!o.metrics_endpoint_file.empty()) std::remove(o.metrics_endpoint_file.c_str());
}

}  // namespace

int main(int argc, char** argv) {
  const double started = seconds_since_epoch();
  Options options;
  if (const std::optional<int> exit_code = parse_flags(argc, argv, options)) return *exit_code;
  if (options.keygen) return run_keygen(options.keygen_prefix);

  const auto log = start_logging(options.log_level);
  keep_freed_memory();
  const sigset_t stop_signals = block_stop_signals();
  const int exit_code = serve(options, started, stop_signals, log);
  if (exit_code == 0) remove_endpoint_files(options);
  return exit_code;
}
