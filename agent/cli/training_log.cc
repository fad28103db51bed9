#include "training_log.h"

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <stdexcept>

#include "svc/nn/atomic_file.h"

namespace svc::agent {

const std::string& TrainingLog::header() {
  static const std::string h =
      "seconds,steps,steps_per_s,updates,updates_per_s,episodes,mean_return,mean_dirt_cleaned,"
      "mean_efficiency,dropped_episodes,reconnects";
  return h;
}

TrainingLog::TrainingLog(const std::string& path, std::optional<std::uint64_t> continue_after)
    : path_(path) {
  if (continue_after && std::filesystem::exists(path)) {
    std::ifstream in(path);
    std::string line, kept;
    if (!std::getline(in, line) || line != header())
      throw std::runtime_error(path +
                               ": not a training log of this svc-agent (its first line is not " +
                               header() + "); give another --log");
    kept = line + "\n";
    const auto columns = std::count(header().begin(), header().end(), ',') + 1;
    while (std::getline(in, line)) {
      // A row cut short by a kill ends the part kept, as does the first row past the step.
      if (std::count(line.begin(), line.end(), ',') + 1 != columns) break;
      const auto a = line.find(',');
      std::uint64_t steps = 0;
      try {
        steps = std::stoull(line.substr(a + 1, line.find(',', a + 1) - a - 1));
      } catch (const std::exception&) {
        break;
      }
      if (steps > *continue_after) break;
      kept += line + "\n";
    }
    nn::write_file_atomically(path, {kept});
    out_.open(path, std::ios::app);
  } else {
    out_.open(path, std::ios::trunc);
    if (out_) out_ << header() << "\n" << std::flush;
  }
  if (!out_) throw std::runtime_error(path + ": cannot open for writing");
}

void TrainingLog::write(const Progress& p) {
  char line[320];
  std::snprintf(line, sizeof line, "%.3f,%llu,%.1f,%llu,%.2f,%llu,%.6g,%.6g,%.6g,%llu,%llu\n",
                p.seconds, static_cast<unsigned long long>(p.steps), p.steps_per_s,
                static_cast<unsigned long long>(p.updates), p.updates_per_s,
                static_cast<unsigned long long>(p.episodes), p.mean_return, p.mean_dirt_cleaned,
                p.mean_efficiency, static_cast<unsigned long long>(p.dropped_episodes),
                static_cast<unsigned long long>(p.reconnects));
  out_ << line << std::flush;
}

}  // namespace svc::agent
