// The agent benchmarks' last line: every figure as one JSON object, keys in sorted order, so
// a script reads a run with one json.loads.
#pragma once

#include <cstdio>
#include <map>
#include <string>

namespace svc::bench {

inline void print_json_line(const std::map<std::string, double>& figures, int decimals = 1) {
  std::string out = "{";
  for (const auto& [key, value] : figures) {
    char buf[128];
    std::snprintf(buf, sizeof buf, "%s\"%s\": %.*f", out.size() > 1 ? ", " : "", key.c_str(),
                  decimals, value);
    out += buf;
  }
  std::printf("%s}\n", out.c_str());
}

}  // namespace svc::bench
