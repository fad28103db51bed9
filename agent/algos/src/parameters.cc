#include "svc/agent/parameters.h"

#include <cmath>
#include <cstdio>
#include <limits>
#include <stdexcept>

namespace svc::agent {
namespace {

double parse_number(const std::string& name, const std::string& text) {
  std::size_t used = 0;
  double v = 0;
  try {
    v = std::stod(text, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used == 0 || used != text.size())
    throw std::invalid_argument("parameter " + name + ": '" + text + "' is not a number");
  // A NaN or infinite rate would train a whole run on NaN weights before anything noticed.
  if (!std::isfinite(v))
    throw std::invalid_argument("parameter " + name + ": '" + text + "' is not a finite number");
  return v;
}

std::string format(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}

}  // namespace

void Parameters::set(const std::string& assignment) {
  const auto eq = assignment.find('=');
  if (eq == std::string::npos || eq == 0)
    throw std::invalid_argument("parameter '" + assignment + "': expected name=value");
  given_[assignment.substr(0, eq)] = assignment.substr(eq + 1);
}

double Parameters::number(const std::string& name, double fallback) {
  auto it = given_.find(name);
  const double v = it == given_.end() ? fallback : parse_number(name, it->second);
  used_[name] = format(v);
  return v;
}

int Parameters::integer(const std::string& name, int fallback) {
  const double v = number(name, fallback);
  // The range first: casting a double outside int's range is undefined.
  if (v < std::numeric_limits<int>::min() || v > std::numeric_limits<int>::max())
    throw std::invalid_argument("parameter " + name + ": " + format(v) +
                                " is outside the integers this parameter can hold");
  if (v != static_cast<double>(static_cast<int>(v)))
    throw std::invalid_argument("parameter " + name + ": expected an integer");
  used_[name] = std::to_string(static_cast<int>(v));
  return static_cast<int>(v);
}

int Parameters::integer_in(const std::string& name, int fallback, int low, int high) {
  const int v = integer(name, fallback);
  if (v < low || v > high)
    throw std::invalid_argument("parameter " + name + ": " + std::to_string(v) +
                                " is not between " + std::to_string(low) + " and " +
                                std::to_string(high));
  return v;
}

void Parameters::check_all_used(const std::string& algorithm) const {
  std::string unknown;
  for (const auto& [k, v] : given_)
    if (!used_.count(k)) unknown += (unknown.empty() ? "" : ", ") + k;
  if (unknown.empty()) return;
  std::string known;
  for (const auto& [k, v] : used_) known += (known.empty() ? "" : ", ") + k;
  throw std::invalid_argument(algorithm + " has no parameter " + unknown +
                              " (it takes: " + (known.empty() ? "none" : known) + ")");
}

std::string Parameters::text() const {
  std::string s;
  for (const auto& [k, v] : used_) s += (s.empty() ? "" : ";") + k + "=" + v;
  return s;
}

Parameters Parameters::parse(const std::string& text) {
  Parameters p;
  std::size_t start = 0;
  while (start < text.size()) {
    auto end = text.find(';', start);
    if (end == std::string::npos) end = text.size();
    if (end > start) p.set(text.substr(start, end - start));
    start = end + 1;
  }
  return p;
}

}  // namespace svc::agent
