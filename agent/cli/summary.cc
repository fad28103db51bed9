#include "summary.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <ostream>
#include <stdexcept>

namespace svc::agent {

std::vector<MetricSummary> summarize(const std::vector<EpisodeResult>& results) {
  std::vector<MetricSummary> out;
  for (const auto& name : metric_names()) {
    MetricSummary s{name};
    if (!results.empty()) {
      s.min = s.max = metric(results.front().info, name);
      for (const auto& r : results) {
        const double v = metric(r.info, name);
        s.mean += v;
        s.min = std::min(s.min, v);
        s.max = std::max(s.max, v);
      }
      s.mean /= static_cast<double>(results.size());
      for (const auto& r : results) s.stddev += std::pow(metric(r.info, name) - s.mean, 2);
      // Sample standard deviation: the episodes are a sample of the maps.
      s.stddev =
          results.size() > 1 ? std::sqrt(s.stddev / static_cast<double>(results.size() - 1)) : 0;
    }
    out.push_back(s);
  }
  return out;
}

double mean_metric(const std::vector<EpisodeResult>& results, const std::string& name) {
  double sum = 0;
  for (const auto& r : results) sum += metric(r.info, name);
  return results.empty() ? 0.0 : sum / static_cast<double>(results.size());
}

void print_summary(std::ostream& out, const std::string& agent,
                   const std::vector<EpisodeResult>& results) {
  char line[160];
  std::snprintf(line, sizeof line, "%s: %zu episodes\n%-14s %12s %12s %12s %12s\n", agent.c_str(),
                results.size(), "metric", "mean", "std", "min", "max");
  out << line;
  for (const auto& s : summarize(results)) {
    std::snprintf(line, sizeof line, "%-14s %12.4f %12.4f %12.4f %12.4f\n", s.name.c_str(), s.mean,
                  s.stddev, s.min, s.max);
    out << line;
  }
  print_known_left(out, results);
}

void print_known_left(std::ostream& out, const std::vector<EpisodeResult>& results) {
  // What the robot knew was left when it ran out of steps: whether it had explored everything
  // (frontier 0) and how much dirt it had seen and not cleaned - why it did not STOP.
  int limit = 0, explored = 0, known = 0;
  double dirt = 0;
  for (const auto& r : results) {
    if (r.known_dirt_end < 0) return;  // not the memory observation
    if (!r.truncated) continue;
    ++limit;
    explored += r.frontier_end == 0;
    known += r.known_dirt_end > 0;
    dirt += r.known_dirt_end;
  }
  char line[256];
  std::snprintf(line, sizeof line,
                "at the step limit: %d of %zu episodes; of them %d with nothing left to explore "
                "(frontier 0), %d with known reachable dirt left (mean %.1f cells, counted to "
                "255)\n",
                limit, results.size(), explored, known, limit ? dirt / limit : 0.0);
  out << line;
}

void write_episode_csv(const std::string& path, const std::string& agent,
                       const std::vector<EpisodeResult>& results) {
  std::ofstream f(path, std::ios::trunc);
  if (!f) throw std::runtime_error(path + ": cannot open for writing");
  f << "agent,seed";
  for (const auto& n : metric_names()) f << ',' << n;
  f << '\n';
  for (const auto& r : results) {
    f << agent << ',' << r.seed;
    for (const auto& n : metric_names()) {
      char buf[32];
      std::snprintf(buf, sizeof buf, "%.10g", metric(r.info, n));
      f << ',' << buf;
    }
    f << '\n';
  }
  if (!f) throw std::runtime_error(path + ": write failed");
}

}  // namespace svc::agent
