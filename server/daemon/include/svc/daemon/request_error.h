// A request the server refuses. Dispatch throws it wherever it finds the fault; the server
// turns it into `Response.error` in one place, so every refusal has a code, the field at
// fault and a message a person can act on.
#pragma once

#include <stdexcept>
#include <string>

#include "svc/v1/svc.pb.h"

namespace svc::daemon {

class RequestError : public std::runtime_error {
 public:
  RequestError(v1::Error::Code code, std::string field, const std::string& message)
      : std::runtime_error(message), code_(code), field_(std::move(field)) {}
  v1::Error::Code code() const { return code_; }
  const std::string& field() const { return field_; }

 private:
  v1::Error::Code code_;
  std::string field_;
};

}  // namespace svc::daemon
