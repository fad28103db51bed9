#include "svc/client/client.h"

#include <malloc.h>

#include <cstring>
#include <deque>
#include <mutex>
#include <random>
#include <stdexcept>
#include <utility>
#include <zmq.hpp>

#include "batch_decode.h"
#include "response_reader.h"

namespace svc {

ServerError::ServerError(v1::Error::Code code, std::string field, const std::string& message)
    : std::runtime_error(v1::Error::Code_Name(code) + ": " + message +
                         (field.empty() ? "" : " [" + field + "]")),
      code_(code),
      field_(std::move(field)) {}

namespace {

using SteadyClock = std::chrono::steady_clock;

// 16 random bytes; ZeroMQ reserves routing ids that start with a zero byte.
std::string random_routing_id() {
  std::random_device rd;
  std::string id(16, '\0');
  for (auto& c : id) c = static_cast<char>(rd() & 0xff);
  if (id[0] == '\0') id[0] = 's';
  return id;
}

// See ClientOptions::tune_allocator.
void keep_freed_memory() {
  static std::once_flag once;
  std::call_once(once, [] {
    mallopt(M_MMAP_THRESHOLD, 64 << 20);
    mallopt(M_TRIM_THRESHOLD, 256 << 20);
  });
}

const char* payload_name(int payload_case) {
  const auto* field = v1::Response::descriptor()->FindFieldByNumber(payload_case);
  return field ? field->name().c_str() : "nothing";
}

}  // namespace

struct Client::Impl {
  struct Pending {
    std::uint64_t id;
    SteadyClock::time_point deadline;
  };

  Impl(const std::string& endpoint, const ClientOptions& options)
      : endpoint(endpoint), options(options), routing_id(random_routing_id()) {
    open();
  }

  void open() {
    socket = zmq::socket_t(context, zmq::socket_type::dealer);
    // The same identity on every socket: the server ties handles to it (ROUTER_HANDOVER).
    socket.set(zmq::sockopt::routing_id, zmq::buffer(routing_id));
    socket.set(zmq::sockopt::linger, 0);
    if (!options.curve_server_key.empty()) {
      socket.set(zmq::sockopt::curve_serverkey, options.curve_server_key);
      socket.set(zmq::sockopt::curve_publickey, options.curve_public_key);
      socket.set(zmq::sockopt::curve_secretkey, options.curve_secret_key);
    }
    try {
      socket.connect(endpoint);
    } catch (const zmq::error_t& e) {
      // ZeroMQ says only "Invalid argument": name what was wrong with what.
      throw std::invalid_argument("svc client: cannot connect to '" + endpoint + "': " + e.what() +
                                  " (expected tcp://HOST:PORT, e.g. tcp://127.0.0.1:5555)");
    }
  }

  // Lazy Pirate: the old socket may hold a half-sent request or a reply that will never
  // come, so it is dropped; the next call says hello on a fresh one.
  [[noreturn]] void give_up(const std::string& what) {
    socket.close();
    open();
    greeted = false;
    pending.clear();
    throw TimeoutError("no answer from " + endpoint + " to " + what + " within " +
                       std::to_string(options.deadline.count()) +
                       " ms; is svc-server running there? The next call reconnects");
  }

  std::uint64_t send(v1::Request& request, SteadyClock::time_point deadline, const char* what) {
    const std::uint64_t id = next_request_id++;
    request.set_request_id(id);
    const std::size_t size = request.ByteSizeLong();
    zmq::message_t message(size);
    request.SerializeWithCachedSizesToArray(static_cast<std::uint8_t*>(message.data()));
    for (;;) {
      if (socket.send(message, zmq::send_flags::dontwait)) return id;
      zmq::pollitem_t items[] = {{socket.handle(), 0, ZMQ_POLLOUT, 0}};
      const auto left = deadline - SteadyClock::now();
      if (left <= SteadyClock::duration::zero()) give_up(what);
      zmq::poll(items, 1, std::chrono::ceil<std::chrono::milliseconds>(left));
    }
  }

  // The reply to request `id`; replies to earlier requests (given up on) are dropped. With
  // `leave_batch`, a reset's or step's batch is left to decode_batch(batch_fields).
  const v1::Response& await(std::uint64_t id, SteadyClock::time_point deadline, const char* what,
                            bool leave_batch = false) {
    for (;;) {
      const auto left = deadline - SteadyClock::now();
      // Past the deadline, a reply already here still came in time: the caller was busy
      // between send_step() and receive_step() (a learner's update), not the server late.
      const bool late = left <= SteadyClock::duration::zero();
      // A blocking receive bounded by ZMQ_RCVTIMEO: one wait, as cheap as a bare recv (a poll
      // first would cost extra system calls on every round trip).
      socket.set(
          zmq::sockopt::rcvtimeo,
          late ? 0 : static_cast<int>(std::chrono::ceil<std::chrono::milliseconds>(left).count()));
      if (!socket.recv(reply)) {
        if (late) give_up(what);
        continue;
      }
      // A REQ-style envelope would put an empty frame first: the payload is the last frame.
      while (reply.more()) {
        if (!socket.recv(reply)) break;
      }
      if (!parse_reply(leave_batch)) {
        throw ProtocolError("the reply from " + endpoint + " to " + what +
                            " is not a protocol v1 Response; is that an svc-server?");
      }
      if (response.request_id() == id) return response;
      // Id 0 is the server saying it could not read our request at all.
      if (response.request_id() == 0 && response.has_error()) return response;
    }
  }

  // Reads `reply` into `response`, a batch's observations left in `reply` (`observations`).
  // A step result is read into the previous one after clearing it, which keeps its buffers:
  // parsing from scratch would free and reallocate every column of every batch.
  bool parse_reply(bool leave_batch) {
    if (response.has_step()) {
      response.mutable_step()->Clear();
      response.clear_request_id();
      response.GetReflection()->MutableUnknownFields(&response)->Clear();
    } else {
      response.Clear();
    }
    return detail::read_response({static_cast<const char*>(reply.data()), reply.size()}, response,
                                 observations, leave_batch ? &batch_fields : nullptr);
  }

  void greet(SteadyClock::time_point deadline) {
    v1::Request request;
    auto* hello_request = request.mutable_hello();
    hello_request->set_protocol_version(v1::PROTOCOL_VERSION_CURRENT);
    hello_request->set_client_name(options.client_name);
    const v1::Response& r = await(send(request, deadline, "hello"), deadline, "hello");
    if (r.has_error()) {
      if (r.error().code() == v1::Error::FAILED_PRECONDITION) {
        throw ProtocolError("svc-server at " + endpoint +
                            " refused the handshake: " + r.error().message());
      }
      throw ServerError(r.error().code(), r.error().field(), r.error().message());
    }
    if (!r.has_hello() || r.hello().protocol_version() != v1::PROTOCOL_VERSION_CURRENT) {
      throw ProtocolError("svc-server at " + endpoint + " speaks protocol version " +
                          std::to_string(r.hello().protocol_version()) + ", this client " +
                          std::to_string(static_cast<int>(v1::PROTOCOL_VERSION_CURRENT)));
    }
    hello = r.hello();
    greeted = true;
  }

  void no_pipelined_steps(const char* what) const {
    if (!pending.empty()) {
      throw std::logic_error(std::string(what) + " called with " + std::to_string(pending.size()) +
                             " step(s) sent but not received; call receive_step() first");
    }
  }

  // One checked round trip: hello first if needed, then `request`, whose reply must carry
  // `expected` or an Error (thrown as ServerError).
  const v1::Response& round_trip(v1::Request& request, v1::Response::PayloadCase expected,
                                 const char* what) {
    no_pipelined_steps(what);
    const auto deadline = SteadyClock::now() + options.deadline;
    if (!greeted) greet(deadline);
    return check(await(send(request, deadline, what), deadline, what), expected, what);
  }

  const v1::Response& check(const v1::Response& r, v1::Response::PayloadCase expected,
                            const char* what) const {
    if (r.has_error()) throw ServerError(r.error().code(), r.error().field(), r.error().message());
    if (r.payload_case() != expected) {
      throw ProtocolError(std::string("the server answered ") + payload_name(r.payload_case()) +
                          " to " + what);
    }
    return r;
  }

  std::string endpoint;
  ClientOptions options;
  std::string routing_id;
  zmq::context_t context{1};
  zmq::socket_t socket;
  std::uint64_t next_request_id = 1;
  bool greeted = false;
  v1::HelloResponse hello;
  std::deque<Pending> pending;
  v1::Request step_request;  // reused: the hot path allocates as little as it can
  zmq::message_t reply;
  v1::Response response;
  std::string_view observations;     // the last batch's, in `reply`
  detail::BatchFields batch_fields;  // the last step's other fields, in `reply`
};

Client::Client(std::string endpoint, ClientOptions options)
    : endpoint_(std::move(endpoint)),
      options_(std::move(options)),
      impl_(std::make_unique<Impl>(endpoint_, options_)) {
  if (options_.tune_allocator) keep_freed_memory();
}

Client::~Client() = default;

const v1::HelloResponse& Client::hello() {
  impl_->no_pipelined_steps("hello");
  if (!impl_->greeted) impl_->greet(SteadyClock::now() + options_.deadline);
  return impl_->hello;
}

Made Client::make(const v1::EnvConfig& config, int num_copies, std::uint64_t seed,
                  v1::AutoresetMode autoreset) {
  if (num_copies < 1) throw std::invalid_argument("num_copies must be at least 1");
  v1::Request request;
  auto* make = request.mutable_make();
  *make->mutable_config() = config;
  make->set_num_copies(static_cast<std::uint32_t>(num_copies));
  make->set_seed(seed);
  make->set_autoreset(autoreset);
  const auto& r = impl_->round_trip(request, v1::Response::kMake, "make");
  return Made{r.make().handle(), r.make().spec()};
}

Batch Client::reset(std::uint64_t handle, std::optional<std::uint64_t> seed,
                    std::span<const int> copies) {
  v1::Request request;
  auto* reset = request.mutable_reset();
  reset->set_handle(handle);
  if (seed) reset->set_seed(*seed);
  for (int c : copies) {
    if (c < 0) throw std::invalid_argument("copy indices are never negative");
    reset->add_copies(static_cast<std::uint32_t>(c));
  }
  const auto& r = impl_->round_trip(request, v1::Response::kReset, "reset");
  Batch batch;
  detail::decode_batch(r.reset().batch(), impl_->observations, batch);
  return batch;
}

Batch Client::reset_with_seeds(std::uint64_t handle, std::span<const std::uint64_t> seeds,
                               std::span<const int> copies) {
  v1::Request request;
  auto* reset = request.mutable_reset();
  reset->set_handle(handle);
  reset->mutable_seeds()->Add(seeds.begin(), seeds.end());
  for (int c : copies) {
    if (c < 0) throw std::invalid_argument("copy indices are never negative");
    reset->add_copies(static_cast<std::uint32_t>(c));
  }
  const auto& r = impl_->round_trip(request, v1::Response::kReset, "reset");
  if (!seeds.empty() && !r.reset().seeds_applied()) {
    throw ServerError(v1::Error::UNIMPLEMENTED, "seeds",
                      "the server at " + endpoint_ +
                          " reset the copies without their seeds: it predates per-copy seeds "
                          "(ResetRequest.seeds); upgrade the server");
  }
  Batch batch;
  detail::decode_batch(r.reset().batch(), impl_->observations, batch);
  return batch;
}

Batch Client::step(std::uint64_t handle, std::span<const std::uint8_t> actions) {
  Batch batch;
  step(handle, actions, batch);
  return batch;
}

void Client::step(std::uint64_t handle, std::span<const std::uint8_t> actions, Batch& out) {
  impl_->no_pipelined_steps("step");
  send_step(handle, actions);
  receive_step(out);
}

void Client::send_step(std::uint64_t handle, std::span<const std::uint8_t> actions) {
  const auto deadline = SteadyClock::now() + options_.deadline;
  if (!impl_->greeted) {
    impl_->no_pipelined_steps("send_step after a reconnect");
    impl_->greet(deadline);
  }
  auto* step = impl_->step_request.mutable_step();
  step->set_handle(handle);
  step->set_actions(actions.data(), actions.size());
  const std::uint64_t id = impl_->send(impl_->step_request, deadline, "step");
  impl_->pending.push_back({id, deadline});
}

Batch Client::receive_step() {
  Batch batch;
  receive_step(batch);
  return batch;
}

void Client::receive_step(Batch& out) {
  if (impl_->pending.empty()) throw std::logic_error("receive_step() without a send_step()");
  const Impl::Pending p = impl_->pending.front();
  impl_->pending.pop_front();
  const auto& r = impl_->await(p.id, p.deadline, "step", /*leave_batch=*/true);
  impl_->check(r, v1::Response::kStep, "step");
  // Straight from the received bytes into `out`, unless protobuf had to read the reply.
  if (impl_->batch_fields.read) {
    detail::decode_batch(impl_->batch_fields, impl_->observations, out);
  } else {
    detail::decode_batch(r.step().batch(), impl_->observations, out);
  }
}

Rendered Client::render(std::uint64_t handle, int copy, v1::RenderFormat format) {
  if (copy < 0) throw std::invalid_argument("copy indices are never negative");
  v1::Request request;
  auto* render = request.mutable_render();
  render->set_handle(handle);
  render->set_copy(static_cast<std::uint32_t>(copy));
  render->set_format(format);
  const auto& r = impl_->round_trip(request, v1::Response::kRender, "render");
  return Rendered{static_cast<int>(r.render().height()), static_cast<int>(r.render().width()),
                  static_cast<int>(r.render().channels()), r.render().format(), r.render().data()};
}

void Client::close(std::uint64_t handle) {
  v1::Request request;
  request.mutable_close()->set_handle(handle);
  impl_->round_trip(request, v1::Response::kClose, "close");
}

std::chrono::nanoseconds Client::ping() {
  v1::Request request;
  request.mutable_ping();
  const auto start = SteadyClock::now();
  impl_->round_trip(request, v1::Response::kPing, "ping");
  return SteadyClock::now() - start;
}

v1::Response Client::call(v1::Request request) {
  impl_->no_pipelined_steps("call");
  const auto deadline = SteadyClock::now() + options_.deadline;
  v1::Response response = impl_->await(impl_->send(request, deadline, "call"), deadline, "call");
  // The whole Response, observations back in their batch.
  v1::Batch* batch = response.has_step()    ? response.mutable_step()->mutable_batch()
                     : response.has_reset() ? response.mutable_reset()->mutable_batch()
                                            : nullptr;
  if (batch && batch->observations().empty()) {
    batch->set_observations(impl_->observations.data(), impl_->observations.size());
  }
  return response;
}

}  // namespace svc
