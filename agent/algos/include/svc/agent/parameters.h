// An agent's hyper-parameters, set by name from the command line (--param name=value) and
// kept in checkpoints. Every agent reads its own with a default; a name no agent read is a
// typo, reported by check_all_used() instead of being silently ignored.
#pragma once

#include <map>
#include <set>
#include <string>

namespace svc::agent {

class Parameters {
 public:
  Parameters() = default;
  explicit Parameters(std::map<std::string, std::string> values) : given_(std::move(values)) {}

  // Parses "name=value"; throws std::invalid_argument without '='.
  void set(const std::string& assignment);
  void set(const std::string& name, const std::string& value) { given_[name] = value; }

  // The value given, or `fallback`; throws std::invalid_argument naming the parameter for
  // text that is not a finite number (or not an integer in int's range).
  double number(const std::string& name, double fallback);
  int integer(const std::string& name, int fallback);
  // integer() between `low` and `high`, both included: a layer's width, a memory's size.
  int integer_in(const std::string& name, int fallback, int low, int high);

  // Throws std::invalid_argument naming every given parameter nobody read.
  void check_all_used(const std::string& algorithm) const;
  // "name=value;..." of every parameter read, with the values in force.
  std::string text() const;
  // The inverse of text().
  static Parameters parse(const std::string& text);
  const std::map<std::string, std::string>& given() const { return given_; }

 private:
  std::map<std::string, std::string> given_;
  std::map<std::string, std::string> used_;
};

}  // namespace svc::agent
