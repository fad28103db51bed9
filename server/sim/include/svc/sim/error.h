// The simulator reports a caller's mistake as an svc::sim::Error that says what to fix and
// which field is at fault, so the server can turn it into a protocol error code.
#pragma once

#include <stdexcept>
#include <string>

namespace svc::sim {

class Error : public std::runtime_error {
 public:
  enum class Kind {
    kInvalidArgument,     // A value is out of range or malformed.
    kFailedPrecondition,  // Valid, but not in this state (stepping an ended episode).
    kNotFound,            // An index names no copy.
  };
  Error(Kind kind, std::string field, const std::string& message)
      : std::runtime_error(field.empty() ? message : field + ": " + message),
        kind_(kind),
        field_(std::move(field)) {}
  Kind kind() const { return kind_; }
  // The configuration or argument field at fault ("height", "actions[3]"), or empty.
  const std::string& field() const { return field_; }

 private:
  Kind kind_;
  std::string field_;
};

// An invalid configuration: `field()` names the configuration field.
class ConfigError : public Error {
 public:
  ConfigError(std::string field, const std::string& message)
      : Error(Kind::kInvalidArgument, std::move(field), message) {}
};

// A map file or buffer that cannot be read as a map.
class MapError : public Error {
 public:
  explicit MapError(const std::string& message) : Error(Kind::kInvalidArgument, "map", message) {}
};

}  // namespace svc::sim
