// A response being built, and its wire bytes. A reset's or step's observations are the bulk
// of its reply (484 bytes a copy by default, 2 MiB for 4096 copies); they are written once,
// from the simulator's buffer straight into the bytes that go on the wire, instead of being
// copied into the Batch message first and serialized from there. A step's are copied there
// by the threads that step the copies, each its own range while it is still in cache, into a
// buffer that is then handed to ZeroMQ as it is. Each thread that serves keeps one Reply and
// reuses it, so a warm step allocates only the buffer that goes out.
#pragma once

#include <cstdint>
#include <cstdlib>
#include <memory>
#include <span>
#include <string>

#include "svc/daemon/batch_wire.h"
#include "svc/v1/svc.pb.h"

namespace svc::daemon {

struct Handle;

class Reply {
 public:
  Reply() = default;
  ~Reply() { clear(); }
  Reply(const Reply&) = delete;
  Reply& operator=(const Reply&) = delete;

  // Everything but the answer to a reset or step, which batch() and observations() hold.
  const v1::Response& response() const { return response_; }

  // The serialized Response, observations included: size() bytes, then write() them. Valid
  // until the handle is next used, which the client's next request cannot do before its
  // reply is written.
  std::size_t size();
  void write(std::uint8_t* out) const { write(out, false); }

  // A big step's reply is written into a buffer of malloc()'s laid out before the step
  // (place_observations()); take() finishes and hands it over, to be freed by the caller
  // (ZeroMQ does, for a message made from it), or gives only the size when the reply has no
  // such buffer or its layout turned out otherwise: write() it then.
  struct Bytes {
    std::unique_ptr<std::uint8_t, decltype(&std::free)> data{nullptr, &std::free};
    std::size_t size = 0;
  };
  Bytes take();
  std::string serialize();

  // Empties the response (buffers kept) and lets the handle go: once the bytes are written.
  void clear();

 private:
  friend class ServerCore;

  v1::Response& mutable_response() { return response_; }
  // Starts the answer to a reset or step: the Batch to fill, all but the observations.
  v1::Batch* start_batch(v1::Response::PayloadCase payload);
  // For a step whose Batch fields will take `fields` bytes (step_fields_bounds()): where its
  // `bytes` of observations go in the reply's buffer, or nullptr when the layout cannot be
  // known before the step, or the observations are too few for a buffer of their own to pay
  // (set_observations() then has them copied when the reply is written).
  std::uint8_t* place_observations(std::size_t bytes, SizeBounds fields);
  // The observations of that batch: `observations`, kept alive by `handle`.
  void set_observations(std::shared_ptr<const Handle> handle,
                        std::span<const std::uint8_t> observations);

  // The bytes size() counted; the observations are copied unless already in place.
  void write(std::uint8_t* out, bool observations_in_place) const;
  // Bytes before the observations, for a batch of `observations` bytes of them and `fields`
  // bytes of its other fields.
  std::size_t prefix_size(std::size_t observations, std::size_t fields) const;
  // Response.step or Response.reset, the batch aside.
  const google::protobuf::MessageLite& payload() const;

  v1::Response response_;
  v1::Response::PayloadCase batch_payload_ = v1::Response::PAYLOAD_NOT_SET;
  // Kept out of response_ so that their buffers live from reply to reply.
  v1::StepResponse step_;
  v1::ResetResponse reset_;
  v1::Batch batch_;
  BatchWriter writer_;  // sized by size(), for write()
  std::shared_ptr<const Handle> handle_;
  std::span<const std::uint8_t> observations_;
  // place_observations()'s buffer, its capacity and where the observations start in it.
  Bytes placed_;
  std::size_t placed_capacity_ = 0, placed_at_ = 0;
  // From size(), for write().
  std::size_t shell_size_ = 0, payload_size_ = 0, batch_size_ = 0, fields_size_ = 0,
              total_size_ = 0;
};

}  // namespace svc::daemon
