// Observation bytes as a std::string, so that Catch2 compares and prints them in one go.
#pragma once

#include <cstdint>
#include <span>
#include <string>

namespace svc::testing {

inline std::string bytes(std::span<const std::uint8_t> s) {
  return {s.begin(), s.end()};
}

}  // namespace svc::testing
