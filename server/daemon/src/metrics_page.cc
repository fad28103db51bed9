#include "svc/daemon/metrics_page.h"

#include <sys/resource.h>
#include <unistd.h>

#include <chrono>
#include <cinttypes>
#include <cstdio>
#include <fstream>

#include "svc/daemon/server_core.h"

namespace svc::daemon {
namespace {

void header(std::string& out, const char* name, const char* type, const char* help) {
  out += "# HELP ";
  out += name;
  out += ' ';
  out += help;
  out += "\n# TYPE ";
  out += name;
  out += ' ';
  out += type;
  out += '\n';
}

// A label value as the exposition format quotes it.
void append_label(std::string& out, std::string_view value) {
  for (const char c : value) {
    if (c == '\\' || c == '"') out += '\\';
    if (c == '\n') {
      out += "\\n";
      continue;
    }
    out += c;
  }
}

void append_number(std::string& out, std::uint64_t value) {
  char text[24];
  std::snprintf(text, sizeof text, "%" PRIu64, value);
  out += text;
}

void append_number(std::string& out, double value) {
  char text[32];
  std::snprintf(text, sizeof text, "%.9g", value);
  out += text;
}

template <typename T>
void gauge(std::string& out, const char* name, const char* help, T value,
           const char* type = "gauge") {
  header(out, name, type, help);
  out += name;
  out += ' ';
  append_number(out, value);
  out += '\n';
}

void requests_total(std::string& out, const RequestMetrics& m) {
  header(out, "svc_requests_total", "counter",
         "Requests answered, by request kind and status code (OK, or the Error.Code of the "
         "refusal). Kind \"unknown\": a message that is no Request the server knows.");
  for (int k = 0; k < RequestMetrics::kKinds; ++k) {
    const auto kind = static_cast<RequestMetrics::Kind>(k);
    for (int c = 0; c < RequestMetrics::kCodes; ++c) {
      const std::uint64_t n = m.requests(kind, c);
      // Every known kind's OK series is always there (so that rates start at zero); a
      // refusal's series from its first one on.
      if (n == 0 && (c != v1::Error::OK || kind == RequestMetrics::kUnknown)) continue;
      if (!v1::Error::Code_IsValid(c)) continue;
      out += "svc_requests_total{kind=\"";
      out += RequestMetrics::name(kind);
      out += "\",code=\"";
      out += v1::Error::Code_Name(static_cast<v1::Error::Code>(c));
      out += "\"} ";
      append_number(out, n);
      out += '\n';
    }
  }
}

void request_duration(std::string& out, const RequestMetrics& m) {
  header(out, "svc_request_duration_seconds", "histogram",
         "Time from a request's dispatch to its answer being ready, by request kind (waiting "
         "behind a client's earlier request and the socket's transfer are not included).");
  for (int k = 0; k < RequestMetrics::kKinds; ++k) {
    const auto kind = static_cast<RequestMetrics::Kind>(k);
    const std::string labels = std::string("{kind=\"") + std::string(RequestMetrics::name(kind));
    std::uint64_t cumulative = 0;
    for (int b = 0; b <= RequestMetrics::kBuckets; ++b) {
      cumulative += m.latency_bucket(kind, b);
      out += "svc_request_duration_seconds_bucket";
      out += labels;
      out += "\",le=\"";
      out += b < RequestMetrics::kBuckets ? RequestMetrics::kBucketBounds[b].le : "+Inf";
      out += "\"} ";
      append_number(out, cumulative);
      out += '\n';
    }
    out += "svc_request_duration_seconds_sum";
    out += labels;
    out += "\"} ";
    append_number(out, static_cast<double>(m.latency_sum_ns(kind)) / 1e9);
    out += "\nsvc_request_duration_seconds_count";
    out += labels;
    out += "\"} ";
    // The buckets' total rather than a counter of its own: the page stays consistent even
    // while requests are counted during the scrape.
    append_number(out, cumulative);
    out += '\n';
  }
}

}  // namespace

std::string metrics_page(const RequestMetrics& m, const ServerGauges& g) {
  std::string out;
  out.reserve(16 << 10);
  requests_total(out, m);
  request_duration(out, m);
  gauge(out, "svc_env_steps_total", "Environment steps taken: copies stepped by served steps.",
        m.env_steps(), "counter");
  gauge(out, "svc_clients", "Clients (ZeroMQ routing ids) holding at least one handle.", g.clients);
  gauge(out, "svc_handles", "Handles open.", g.handles);
  gauge(out, "svc_copies", "Environment copies across all handles (makes in progress included).",
        g.copies);
  gauge(out, "svc_cells", "Cells (copies x height x width) across all handles.", g.cells);
  gauge(out, "svc_memory_bytes",
        "Bytes the copies of all handles hold, as their makes were charged.", g.memory_bytes);
  gauge(out, "svc_copies_limit", "The server's --max-copies-total.", g.max_copies_total);
  gauge(out, "svc_cells_limit", "The server's --max-cells-total.", g.max_cells_total);
  gauge(out, "svc_memory_limit_bytes", "The server's --max-memory-total.", g.max_memory_total);
  gauge(out, "svc_worker_queue_depth",
        "Slow requests (make, reset, render, close, big steps) waiting for a worker thread.",
        g.worker_queue_depth);
  header(out, "svc_build_info", "gauge", "The server's release and protocol version; always 1.");
  out += "svc_build_info{version=\"";
  append_label(out, server_version());
  out += "\",protocol_version=\"";
  append_number(out, std::uint64_t{v1::PROTOCOL_VERSION_CURRENT});
  out += "\"} 1\n";
  gauge(out, "process_cpu_seconds_total", "User and system CPU time, every thread.", g.cpu_seconds,
        "counter");
  gauge(out, "process_resident_memory_bytes", "Resident memory.", g.resident_bytes);
  gauge(out, "process_start_time_seconds", "When the process started, since the Unix epoch.",
        g.start_time_seconds);
  return out;
}

void read_process_gauges(ServerGauges& g) {
  rusage usage{};
  if (getrusage(RUSAGE_SELF, &usage) == 0) {
    g.cpu_seconds = double(usage.ru_utime.tv_sec) + double(usage.ru_stime.tv_sec) +
                    (double(usage.ru_utime.tv_usec) + double(usage.ru_stime.tv_usec)) / 1e6;
  }
  std::ifstream statm("/proc/self/statm");
  std::uint64_t pages = 0, resident = 0;
  if (statm >> pages >> resident) {
    g.resident_bytes = resident * static_cast<std::uint64_t>(sysconf(_SC_PAGESIZE));
  }
}

}  // namespace svc::daemon
