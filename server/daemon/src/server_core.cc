#include "svc/daemon/server_core.h"

#include <google/protobuf/io/coded_stream.h>
#include <google/protobuf/wire_format_lite.h>
#include <spdlog/spdlog.h>

#include <algorithm>
#include <climits>
#include <limits>
#include <new>
#include <optional>
#include <span>
#include <vector>

#include "svc/daemon/batch_encoder.h"
#include "svc/daemon/batch_wire.h"
#include "svc/daemon/env_config.h"
#include "svc/daemon/map_size_guard.h"
#include "svc/daemon/request_cost.h"
#include "svc/daemon/request_error.h"
#include "svc/sim/error.h"
#include "svc/sim/map.h"
#include "svc/sim/render.h"

#ifndef SVC_VERSION
#define SVC_VERSION "0.0.0"
#endif

namespace svc::daemon {
namespace {

// Below this many copies per thread, waking a worker costs more than it saves. A step of
// 256 copies (~40 us of stepping and copying) split in four was slower than on one thread in
// 4 of 5 interleaved runs, by up to 35 % (load 6-9): a worker that wakes late, or is
// preempted holding its part, stalls the whole reply; 64 a part had it split.
constexpr int kCopiesPerPart = 256;

v1::Error::Code code_of(sim::Error::Kind kind) {
  switch (kind) {
    case sim::Error::Kind::kInvalidArgument:
      return v1::Error::INVALID_ARGUMENT;
    case sim::Error::Kind::kFailedPrecondition:
      return v1::Error::FAILED_PRECONDITION;
    case sim::Error::Kind::kNotFound:
      return v1::Error::NOT_FOUND;
  }
  return v1::Error::INTERNAL;
}

void refuse_if(bool refused, const std::string& field, const std::string& message) {
  if (refused) throw RequestError(v1::Error::RESOURCE_EXHAUSTED, field, message);
}

// Sides and copies of a make against the limits on one handle.
void check_make_limits(const Limits& limits, std::uint64_t copies, int height, int width) {
  refuse_if(static_cast<std::uint32_t>(height) > limits.max_grid_side, "config.height",
            "height " + std::to_string(height) + " is over this server's limit of " +
                std::to_string(limits.max_grid_side) + " cells");
  refuse_if(static_cast<std::uint32_t>(width) > limits.max_grid_side, "config.width",
            "width " + std::to_string(width) + " is over this server's limit of " +
                std::to_string(limits.max_grid_side) + " cells");
  refuse_if(copies > limits.max_copies_per_handle, "num_copies",
            std::to_string(copies) + " copies asked, this server allows at most " +
                std::to_string(limits.max_copies_per_handle) + " per handle");
}

// What one copy of `config` holds, measured on a copy built for the purpose (a ConfigError or
// MapError comes from here as it would from building them all): its storage once reset, half
// as much again for what an episode grows (the compass's fields through heavy dirt, built the
// first time an episode needs them, are up to a third more; the search queues a few percent),
// and its observation twice more for a reply (the message, then the frame sent).
std::uint64_t copy_bytes(const sim::Config& config, sim::Autoreset autoreset) {
  sim::VectorEnv probe(config, 1, 0, autoreset);
  probe.reset();
  return probe.heap_bytes() / 2 * 3 + 2 * probe.observation_size();
}

std::string mebibytes(std::uint64_t bytes) {
  return std::to_string((bytes + (1u << 20) - 1) >> 20) + " MiB";
}

// A make's footprint against what all handles already use.
void check_totals(const Limits& limits, const Footprint& in_use, const Footprint& make, int height,
                  int width) {
  refuse_if(in_use.copies + make.copies > limits.max_copies_total, "num_copies",
            std::to_string(make.copies) + " copies asked, but " + std::to_string(in_use.copies) +
                " of the server's " + std::to_string(limits.max_copies_total) +
                " are in use; close handles or ask for fewer");
  refuse_if(in_use.cells + make.cells > limits.max_cells_total, "num_copies",
            std::to_string(make.copies) + " copies of " + std::to_string(height) + "x" +
                std::to_string(width) + " need " + std::to_string(make.cells) + " cells, but " +
                std::to_string(in_use.cells) + " of the server's " +
                std::to_string(limits.max_cells_total) + " are in use");
  refuse_if(in_use.bytes + make.bytes > limits.max_memory_total, "num_copies",
            std::to_string(make.copies) + " copies of this configuration hold " +
                mebibytes(make.bytes) + " (" + std::to_string(make.bytes / make.copies) +
                " bytes each), but " + mebibytes(in_use.bytes) + " of the server's " +
                mebibytes(limits.max_memory_total) +
                " are in use; close handles, or ask for fewer copies, a smaller view_radius or "
                "fewer memory_levels");
}

// ResetRequest.seeds: copies[k] (or copy k when `copies` is empty) re-seeded with seeds[k].
// The simulator checks the copy indices and, on a wrong one, resets nothing; checked here is
// what only the protocol knows: seed and seeds exclude each other, and a wrong count is told
// in the request's own terms.
void reset_with_seeds(sim::VectorEnv& env, const v1::ResetRequest& req,
                      const std::vector<int>& copies) {
  const std::size_t expected = copies.empty() ? std::size_t(env.size()) : copies.size();
  if (req.has_seed()) {
    throw RequestError(v1::Error::INVALID_ARGUMENT, "seeds",
                       "give seed (copy i gets seed + i) or seeds (one per copy), not both");
  }
  if (std::size_t(req.seeds_size()) != expected) {
    throw RequestError(v1::Error::INVALID_ARGUMENT, "seeds",
                       std::to_string(req.seeds_size()) + " seeds for " + std::to_string(expected) +
                           (copies.empty() ? " copies: give one per copy of the handle"
                                           : " copies listed: give one per entry of copies"));
  }
  env.reset(std::span<const std::uint64_t>(req.seeds().data(), req.seeds().size()), copies);
}

}  // namespace

std::string_view server_version() {
  return SVC_VERSION;
}

std::string client_tag(std::string_view client) {
  static constexpr char kHex[] = "0123456789abcdef";
  std::string tag;
  for (std::size_t i = 0; i < client.size() && i < 4; ++i) {
    const auto b = static_cast<unsigned char>(client[i]);
    tag += kHex[b >> 4];
    tag += kHex[b & 15];
  }
  return tag.empty() ? "-" : tag;
}

std::string_view kind_name(const v1::Request& request) {
  if (request.payload_case() == v1::Request::PAYLOAD_NOT_SET) return "unknown";
  const auto* field = v1::Request::descriptor()->FindFieldByNumber(request.payload_case());
  return field ? std::string_view(field->name()) : std::string_view("unknown");
}

ServerCore::ServerCore(Limits limits, int threads, std::shared_ptr<spdlog::logger> logger)
    : limits_(limits),
      pool_(threads),
      log_(logger ? std::move(logger) : std::make_shared<spdlog::logger>("svc-null")) {}

bool ServerCore::parse(std::string_view bytes, v1::Request& request) {
  if (bytes.size() > static_cast<std::size_t>(INT_MAX) ||
      !request.ParseFromArray(bytes.data(), static_cast<int>(bytes.size()))) {
    request.Clear();
    return false;
  }
  return true;
}

std::string ServerCore::unreadable(std::size_t bytes) {
  return "the message (" + std::to_string(bytes) +
         " bytes) is not a serialized svc.v1.Request (or one of its strings is not UTF-8); "
         "send one Request per ZeroMQ message";
}

void ServerCore::serve(std::string_view client, const v1::Request& request, Reply& reply,
                       Clock::time_point now) {
  const Clock::time_point started = Clock::now();
  reply.clear();
  ++requests_;
  reply.mutable_response().set_request_id(request.request_id());
  const auto failed = [&](v1::Error::Code code, const std::string& field,
                          const std::string& message) {
    fail(client, kind_name(request), request.request_id(), code, field, message, reply);
  };
  try {
    const std::shared_ptr<Handle> used = dispatch(client, request, reply, now);
    if (used) handles_.touch(*used, now + (Clock::now() - started));
  } catch (const RequestError& e) {
    failed(e.code(), e.field(), e.what());
  } catch (const sim::MapError& e) {
    failed(v1::Error::INVALID_ARGUMENT, "config.map_data", e.what());
  } catch (const sim::ConfigError& e) {
    failed(v1::Error::INVALID_ARGUMENT, "config." + e.field(), e.what());
  } catch (const sim::Error& e) {
    failed(code_of(e.kind()), e.field(), e.what());
  } catch (const std::bad_alloc&) {
    failed(v1::Error::RESOURCE_EXHAUSTED, "",
           "the server ran out of memory serving this request; ask for fewer or smaller copies");
  } catch (const std::exception& e) {
    failed(v1::Error::INTERNAL, "", std::string("internal error: ") + e.what());
  }
  if (metrics_) {
    const v1::Response& r = reply.response();
    metrics_->count(RequestMetrics::kind_of(request.payload_case()),
                    r.has_error() ? r.error().code() : v1::Error::OK, Clock::now() - started);
  }
}

std::string ServerCore::handle(std::string_view client, std::string_view request,
                               Clock::time_point now) {
  if (parse(request, request_)) {
    serve(client, request_, reply_, now);
  } else {
    refuse(client, v1::Error::INVALID_ARGUMENT, unreadable(request.size()), reply_);
  }
  std::string bytes = reply_.serialize();
  reply_.clear();  // lets the handle go, as the socket loop does once a reply is sent
  return bytes;
}

void ServerCore::refuse(std::string_view client, v1::Error::Code code, const std::string& message,
                        Reply& reply, std::uint64_t request_id) {
  ++requests_;
  fail(client, "unknown", request_id, code, "", message, reply);
  if (metrics_) metrics_->count(RequestMetrics::kUnknown, code, std::chrono::nanoseconds(0));
}

std::uint64_t ServerCore::request_id_of(std::string_view bytes) {
  google::protobuf::io::CodedInputStream input(
      reinterpret_cast<const std::uint8_t*>(bytes.data()),
      static_cast<int>(std::min<std::size_t>(bytes.size(), INT_MAX)));
  using WireFormatLite = google::protobuf::internal::WireFormatLite;
  for (std::uint32_t tag = input.ReadTag(); tag != 0; tag = input.ReadTag()) {
    if (tag == WireFormatLite::MakeTag(v1::Request::kRequestIdFieldNumber,
                                       WireFormatLite::WIRETYPE_VARINT)) {
      std::uint64_t id = 0;
      return input.ReadVarint64(&id) ? id : 0;
    }
    if (!WireFormatLite::SkipField(&input, tag)) break;
  }
  return 0;
}

std::uint64_t ServerCore::cost_ns(std::string_view client, const v1::Request& request) const {
  std::uint64_t id = 0;
  switch (request.payload_case()) {
    case v1::Request::kReset:
      id = request.reset().handle();
      break;
    case v1::Request::kStep:
      id = request.step().handle();
      break;
    case v1::Request::kRender:
      id = request.render().handle();
      break;
    case v1::Request::kClose:
      id = request.close().handle();
      break;
    default:
      break;
  }
  try {
    const std::shared_ptr<const Handle> handle = id ? handles_.find_own(id, client) : nullptr;
    return request_cost_ns(request, handle.get());
  } catch (const std::exception&) {
    // Not known (out of memory, say): slow, so a worker serves it, where whatever goes wrong
    // becomes the reply instead of reaching the socket loop.
    return std::numeric_limits<std::uint64_t>::max();
  }
}

void ServerCore::fail(std::string_view client, std::string_view kind, std::uint64_t request_id,
                      v1::Error::Code code, const std::string& field, const std::string& message,
                      Reply& reply) {
  reply.clear();
  ++refused_;
  reply.mutable_response().set_request_id(request_id);
  v1::Error* error = reply.mutable_response().mutable_error();
  error->set_code(code);
  error->set_field(field);
  error->set_message(message);
  log_->warn("refused {} from {}: {} {}{}{}", kind, client_tag(client), v1::Error::Code_Name(code),
             message, field.empty() ? "" : " [", field.empty() ? "" : field + "]");
}

std::shared_ptr<Handle> ServerCore::dispatch(std::string_view client, const v1::Request& request,
                                             Reply& reply, Clock::time_point now) {
  switch (request.payload_case()) {
    case v1::Request::kHello:
      hello(client, request.hello(), reply);
      return nullptr;
    case v1::Request::kMake:
      make(client, request.make(), reply, now);
      return nullptr;
    case v1::Request::kReset:
      return reset(client, request.reset(), reply, now);
    case v1::Request::kStep:
      return step(client, request.step(), reply, now);
    case v1::Request::kRender:
      return render(client, request.render(), reply, now);
    case v1::Request::kClose:
      close(client, request.close(), reply);
      return nullptr;
    case v1::Request::kPing:
      reply.mutable_response().mutable_ping()->set_payload(request.ping().payload());
      return nullptr;
    case v1::Request::PAYLOAD_NOT_SET:
      break;
  }
  if (!request.GetReflection()->GetUnknownFields(request).empty()) {
    throw RequestError(v1::Error::UNIMPLEMENTED, "payload",
                       "this server (svc " + std::string(server_version()) +
                           ") does not know the request kind sent; upgrade the server");
  }
  throw RequestError(v1::Error::INVALID_ARGUMENT, "payload",
                     "the request carries no payload: set one of hello, make, reset, step, "
                     "render, close, ping");
}

void ServerCore::hello(std::string_view client, const v1::HelloRequest& req, Reply& reply) {
  constexpr auto kVersion = static_cast<std::uint32_t>(v1::PROTOCOL_VERSION_CURRENT);
  if (req.protocol_version() != kVersion) {
    throw RequestError(
        v1::Error::FAILED_PRECONDITION, "protocol_version",
        "the client speaks protocol version " + std::to_string(req.protocol_version()) +
            ", this server (svc " + std::string(server_version()) + ") speaks protocol version " +
            std::to_string(kVersion) + "; use a client and server built from the same svc.proto");
  }
  v1::HelloResponse* out = reply.mutable_response().mutable_hello();
  out->set_protocol_version(kVersion);
  out->set_server_version(std::string(server_version()));
  limits_.to_proto(out->mutable_limits());
  log_->debug("hello from {} ({})", client_tag(client), req.client_name());
}

void ServerCore::make(std::string_view client, const v1::MakeRequest& req, Reply& reply,
                      Clock::time_point now) {
  sim::Config config = to_sim_config(req.config());
  const sim::Autoreset autoreset = to_sim_autoreset(req.autoreset());
  const std::uint64_t copies = req.num_copies() == 0 ? 1 : req.num_copies();
  config.validate();
  int height = config.height, width = config.width;
  if (config.generator == sim::Generator::kFile) {
    // The map fixes the size; read it once here so the limits are checked before any copy
    // is built.
    check_map_size(config.map_data, limits_.max_grid_side);
    const sim::Map map = sim::parse_map(config.map_data);
    height = map.height;
    width = map.width;
  }
  check_make_limits(limits_, copies, height, width);
  const Footprint footprint{copies, copies * static_cast<std::uint64_t>(height) * width,
                            copies * copy_bytes(config, autoreset)};
  // Counted now, built outside the table's lock.
  HandleTable::Reservation room = handles_.reserve(footprint, [&](const Footprint& in_use) {
    check_totals(limits_, in_use, footprint, height, width);
  });

  Handle handle;
  handle.owner = std::string(client);
  handle.env =
      std::make_unique<sim::VectorEnv>(config, static_cast<int>(copies), req.seed(), autoreset);
  handle.last_used = now;
  fill_spec(*handle.env, height, width, &handle.spec);
  const std::shared_ptr<Handle> made = handles_.add(std::move(handle), std::move(room));

  v1::MakeResponse* out = reply.mutable_response().mutable_make();
  out->set_handle(made->id);
  *out->mutable_spec() = made->spec;
  log_->info("make handle {} for {}: {} x {}x{} {}, seed {}, autoreset {} ({} handles, {} copies)",
             made->id, client_tag(client), copies, height, width, sim::to_string(config.generator),
             req.seed(), sim::to_string(autoreset), handles_.size(), handles_.copies_total());
}

std::shared_ptr<Handle> ServerCore::reset(std::string_view client, const v1::ResetRequest& req,
                                          Reply& reply, Clock::time_point now) {
  std::shared_ptr<Handle> handle = handles_.use(req.handle(), client, now);
  sim::VectorEnv& env = *handle->env;
  std::vector<int> copies;
  copies.reserve(req.copies_size());
  for (std::uint32_t c : req.copies()) {
    copies.push_back(c > static_cast<std::uint32_t>(INT_MAX) ? INT_MAX : static_cast<int>(c));
  }
  if (req.seeds_size() == 0) {
    std::optional<std::uint64_t> seed;
    if (req.has_seed()) seed = req.seed();
    env.reset(seed, copies);
  } else {
    reset_with_seeds(env, req, copies);
  }
  encode_batch(env, reply.start_batch(v1::Response::kReset), /*observations=*/false);
  reply.reset_.set_seeds_applied(req.seeds_size() != 0);
  reply.set_observations(handle, env.observations());
  return handle;
}

std::shared_ptr<Handle> ServerCore::step(std::string_view client, const v1::StepRequest& req,
                                         Reply& reply, Clock::time_point now) {
  std::shared_ptr<Handle> handle = handles_.use(req.handle(), client, now);
  sim::VectorEnv& env = *handle->env;
  const std::span<const std::uint8_t> actions(
      reinterpret_cast<const std::uint8_t*>(req.actions().data()), req.actions().size());
  env.check_actions(actions);
  v1::Batch* batch = reply.start_batch(v1::Response::kStep);
  BatchColumns columns = prepare_batch(env, batch, /*observations=*/false);
  // Each range copies its observations into the reply's buffer right after stepping them.
  columns.observations =
      reply.place_observations(static_cast<std::size_t>(env.size()) * env.observation_size(),
                               step_fields_bounds(static_cast<std::size_t>(env.size()),
                                                  env.autoreset() == sim::Autoreset::kSameStep));
  pool_.parallel_for(env.size(), env.size() / kCopiesPerPart, [&](int begin, int end) {
    env.step_range(actions, begin, end);
    encode_range(env, begin, end, columns);
  });
  encode_finals(env, batch);
  reply.set_observations(handle, env.observations());
  if (metrics_) metrics_->count_env_steps(static_cast<std::uint64_t>(env.size()));
  return handle;
}

std::shared_ptr<Handle> ServerCore::render(std::string_view client, const v1::RenderRequest& req,
                                           Reply& reply, Clock::time_point now) {
  std::shared_ptr<Handle> handle = handles_.use(req.handle(), client, now);
  const sim::VectorEnv& env = *handle->env;
  if (req.copy() >= static_cast<std::uint32_t>(env.size())) {
    throw RequestError(v1::Error::NOT_FOUND, "copy",
                       "copy " + std::to_string(req.copy()) + " does not exist: the handle has " +
                           std::to_string(env.size()) + " copies");
  }
  const v1::RenderFormat format =
      req.format() == v1::RENDER_FORMAT_UNSPECIFIED ? v1::RENDER_FORMAT_PNG : req.format();
  if (format != v1::RENDER_FORMAT_PNG && format != v1::RENDER_FORMAT_RGB) {
    throw RequestError(v1::Error::INVALID_ARGUMENT, "format",
                       "unknown render format " + std::to_string(req.format()) +
                           "; use RENDER_FORMAT_PNG or RENDER_FORMAT_RGB");
  }
  const sim::Env& copy = env.env(static_cast<int>(req.copy()));
  const sim::World& world = copy.world();
  const std::uint64_t bytes = std::uint64_t(sim::render_height(env.config(), world)) *
                              std::uint64_t(sim::render_width(env.config(), world)) * 3;
  refuse_if(bytes > limits_.max_render_bytes, "config.cell_px",
            "the picture would take " + std::to_string(bytes) + " bytes, over the server's " +
                std::to_string(limits_.max_render_bytes) +
                "; make the handle with a smaller cell_px");
  const sim::Image image = sim::render(env.config(), world, copy.explored());
  v1::RenderResponse* out = reply.mutable_response().mutable_render();
  out->set_height(static_cast<std::uint32_t>(image.height));
  out->set_width(static_cast<std::uint32_t>(image.width));
  out->set_channels(3);
  out->set_format(format);
  if (format == v1::RENDER_FORMAT_PNG) {
    out->set_data(sim::encode_png(image));
  } else {
    out->set_data(image.rgb.data(), image.rgb.size());
  }
  return handle;
}

void ServerCore::close(std::string_view client, const v1::CloseRequest& req, Reply& reply) {
  // Its copies are freed when `closed` goes, on this thread and outside the table's lock.
  const ClosedHandle closed = handles_.close(req.handle(), client);
  reply.mutable_response().mutable_close();
  log_->info("close handle {} for {}: {} copies ({} handles, {} copies left)", closed.id,
             client_tag(client), closed.copies, handles_.size(), handles_.copies_total());
}

int ServerCore::reap_idle(Clock::time_point now) {
  if (limits_.idle_timeout_s == 0) return 0;
  const auto reaped = handles_.reap(now, std::chrono::seconds(limits_.idle_timeout_s));
  for (const ClosedHandle& h : reaped) {
    log_->info("reap handle {} of {}: {} copies idle {:.0f} s ({} handles, {} copies left)", h.id,
               client_tag(h.owner), h.copies, h.idle_s, handles_.size(), handles_.copies_total());
  }
  return static_cast<int>(reaped.size());
}

}  // namespace svc::daemon
