// The page `GET /metrics` serves: svc-server's metrics in the Prometheus text exposition
// format (version 0.0.4), from the request counters and what the server holds at the moment.
#pragma once

#include <cstdint>
#include <string>

#include "svc/daemon/request_metrics.h"

namespace svc::daemon {

// What the server holds as the page is written, and the process' own figures.
struct ServerGauges {
  std::uint64_t clients = 0;  // clients (routing ids) holding at least one handle
  std::uint64_t handles = 0;
  std::uint64_t copies = 0;
  std::uint64_t cells = 0;
  std::uint64_t memory_bytes = 0;        // what the copies hold, as their makes were charged
  std::uint64_t worker_queue_depth = 0;  // slow requests waiting for a worker thread
  std::uint64_t max_copies_total = 0;
  std::uint64_t max_cells_total = 0;
  std::uint64_t max_memory_total = 0;
  double start_time_seconds = 0;  // since the Unix epoch
  double cpu_seconds = 0;         // user + system, every thread
  std::uint64_t resident_bytes = 0;
};

// The Content-Type of the page.
inline constexpr const char* kMetricsContentType = "text/plain; version=0.0.4; charset=utf-8";

std::string metrics_page(const RequestMetrics& requests, const ServerGauges& gauges);

// This process' CPU time, resident memory and start time, for ServerGauges.
void read_process_gauges(ServerGauges& gauges);

}  // namespace svc::daemon
