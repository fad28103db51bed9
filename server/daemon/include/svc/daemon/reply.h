// A response being built, and its wire bytes. A reset's or step's observations are the bulk
// of its reply (484 bytes a copy by default, 2 MiB for 4096 copies); they are written once,
// from the simulator's buffer straight into the bytes that go on the wire, instead of being
// copied into the Batch message first and serialized from there. Each thread that serves
// keeps one Reply and reuses it, so a warm step allocates nothing.
#pragma once

#include <cstdint>
#include <memory>
#include <span>
#include <string>

#include "svc/v1/svc.pb.h"

namespace svc::daemon {

struct Handle;

class Reply {
 public:
  Reply() = default;

  // Everything but the answer to a reset or step, which batch() and observations() hold.
  const v1::Response& response() const { return response_; }
  // Response.reset or Response.step when the answer is a batch, PAYLOAD_NOT_SET otherwise.
  v1::Response::PayloadCase batch_payload() const { return batch_payload_; }
  // The answer's batch without its observations, which stay with the simulator until written.
  const v1::Batch& batch() const { return batch_; }
  std::span<const std::uint8_t> observations() const { return observations_; }

  // The serialized Response, observations included: size() bytes, then write() them. Valid
  // until the handle is next used, which the client's next request cannot do before its
  // reply is written.
  std::size_t size();
  void write(std::uint8_t* out) const;
  std::string serialize();

  // Empties the response (buffers kept) and lets the handle go: once the bytes are written.
  void clear();

 private:
  friend class ServerCore;

  v1::Response& mutable_response() { return response_; }
  // Starts the answer to a reset or step: the Batch to fill, all but the observations.
  v1::Batch* start_batch(v1::Response::PayloadCase payload);
  // The observations of that batch: `observations`, kept alive by `handle`.
  void set_observations(std::shared_ptr<const Handle> handle,
                        std::span<const std::uint8_t> observations);

  v1::Response response_;
  v1::Response::PayloadCase batch_payload_ = v1::Response::PAYLOAD_NOT_SET;
  // Kept out of response_ so that their buffers live from reply to reply.
  v1::StepResponse step_;
  v1::ResetResponse reset_;
  v1::Batch batch_;
  std::shared_ptr<const Handle> handle_;
  std::span<const std::uint8_t> observations_;
  // From size(), for write().
  std::size_t shell_size_ = 0, payload_size_ = 0, batch_size_ = 0, total_size_ = 0;
};

}  // namespace svc::daemon
