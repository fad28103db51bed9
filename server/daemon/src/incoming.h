// One request as the ROUTER hands it over: [routing id][payload] from a DEALER, or
// [routing id][empty][payload] from a REQ socket. The reply mirrors the envelope.
#pragma once

#include <cstdint>
#include <string_view>
#include <vector>
#include <zmq.hpp>

namespace svc::daemon {

struct Incoming {
  std::vector<zmq::message_t> frames;
  // Turned away unread: the client had too many requests waiting already. Its payload is
  // dropped; the refusal carries the request's id.
  bool overflowed = false;
  std::uint64_t request_id = 0;

  bool has_delimiter() const { return frames.size() >= 3 && frames[1].size() == 0; }
  std::string_view client() const {
    return {static_cast<const char*>(frames[0].data()), frames[0].size()};
  }
  // Frames after the envelope: one for a well-formed request.
  std::size_t payload_frames() const { return frames.size() - (has_delimiter() ? 2 : 1); }
  std::string_view payload() const {
    return {static_cast<const char*>(frames.back().data()), frames.back().size()};
  }
};

}  // namespace svc::daemon
