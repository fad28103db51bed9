// The client's failures as exception types, so that callers can tell apart what the server
// refused (and why, by its code), a server that did not answer in time, and a peer that is not
// an svc-server speaking protocol v1, and recover from each differently.
#pragma once

#include <stdexcept>
#include <string>

#include "svc/v1/svc.pb.h"

namespace svc {

// The server answered with an Error.
class ServerError : public std::runtime_error {
 public:
  ServerError(v1::Error::Code code, std::string field, const std::string& message);
  v1::Error::Code code() const { return code_; }
  const std::string& field() const { return field_; }

 private:
  v1::Error::Code code_;
  std::string field_;
};

// No answer within the deadline.
class TimeoutError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// The server speaks another protocol version, or answered something that is not protocol v1.
class ProtocolError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace svc
