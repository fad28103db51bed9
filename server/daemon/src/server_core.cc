#include "svc/daemon/server_core.h"

#include <spdlog/spdlog.h>

#include <climits>
#include <new>
#include <optional>
#include <vector>

#include "svc/daemon/batch_encoder.h"
#include "svc/daemon/env_config.h"
#include "svc/daemon/map_size_guard.h"
#include "svc/daemon/request_error.h"
#include "svc/sim/error.h"
#include "svc/sim/map.h"
#include "svc/sim/render.h"

#ifndef SVC_VERSION
#define SVC_VERSION "0.0.0"
#endif

namespace svc::daemon {
namespace {

// Below this many copies per thread, waking a worker costs more than it saves.
constexpr int kCopiesPerPart = 64;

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
  const auto* field = v1::Request::descriptor()->FindFieldByNumber(request.payload_case());
  return field ? std::string_view(field->name()) : std::string_view("unknown");
}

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

// Copies, sides and cells of a make against the limits and what other handles already use.
void check_make_limits(const Limits& limits, const HandleTable& handles, std::uint64_t copies,
                       int height, int width) {
  refuse_if(static_cast<std::uint32_t>(height) > limits.max_grid_side, "config.height",
            "height " + std::to_string(height) + " is over this server's limit of " +
                std::to_string(limits.max_grid_side) + " cells");
  refuse_if(static_cast<std::uint32_t>(width) > limits.max_grid_side, "config.width",
            "width " + std::to_string(width) + " is over this server's limit of " +
                std::to_string(limits.max_grid_side) + " cells");
  refuse_if(copies > limits.max_copies_per_handle, "num_copies",
            std::to_string(copies) + " copies asked, this server allows at most " +
                std::to_string(limits.max_copies_per_handle) + " per handle");
  refuse_if(handles.copies_total() + copies > limits.max_copies_total, "num_copies",
            std::to_string(copies) + " copies asked, but " +
                std::to_string(handles.copies_total()) + " of the server's " +
                std::to_string(limits.max_copies_total) +
                " are in use; close handles or ask for fewer");
  const std::uint64_t cells = copies * static_cast<std::uint64_t>(height) * width;
  refuse_if(handles.cells_total() + cells > limits.max_cells_total, "num_copies",
            std::to_string(copies) + " copies of " + std::to_string(height) + "x" +
                std::to_string(width) + " need " + std::to_string(cells) + " cells, but " +
                std::to_string(handles.cells_total()) + " of the server's " +
                std::to_string(limits.max_cells_total) + " are in use");
}

}  // namespace

std::string_view server_version() {
  return SVC_VERSION;
}

ServerCore::ServerCore(Limits limits, int threads, std::shared_ptr<spdlog::logger> logger)
    : limits_(limits),
      pool_(threads),
      log_(logger ? std::move(logger) : std::make_shared<spdlog::logger>("svc-null")),
      step_result_(std::make_unique<v1::StepResponse>()) {}

ServerCore::~ServerCore() {
  reclaim_lent_messages();
}

void ServerCore::reclaim_lent_messages() {
  if (!step_result_ && response_.has_step()) step_result_.reset(response_.release_step());
}

const v1::Response& ServerCore::serve(std::string_view client, std::string_view request,
                                      Clock::time_point now) {
  reclaim_lent_messages();
  response_.Clear();
  ++requests_;
  if (request.size() > static_cast<std::size_t>(INT_MAX) ||
      !request_.ParseFromArray(request.data(), static_cast<int>(request.size()))) {
    request_.Clear();
    fail(client, v1::Error::INVALID_ARGUMENT, "",
         "the message (" + std::to_string(request.size()) +
             " bytes) is not a serialized svc.v1.Request (or one of its strings is not UTF-8); "
             "send one Request per ZeroMQ message");
    return response_;
  }
  response_.set_request_id(request_.request_id());
  try {
    dispatch(client, now);
  } catch (const RequestError& e) {
    fail(client, e.code(), e.field(), e.what());
  } catch (const sim::MapError& e) {
    fail(client, v1::Error::INVALID_ARGUMENT, "config.map_data", e.what());
  } catch (const sim::ConfigError& e) {
    fail(client, v1::Error::INVALID_ARGUMENT, "config." + e.field(), e.what());
  } catch (const sim::Error& e) {
    fail(client, code_of(e.kind()), e.field(), e.what());
  } catch (const std::bad_alloc&) {
    fail(client, v1::Error::RESOURCE_EXHAUSTED, "",
         "the server ran out of memory serving this request; ask for fewer or smaller copies");
  } catch (const std::exception& e) {
    fail(client, v1::Error::INTERNAL, "", std::string("internal error: ") + e.what());
  }
  return response_;
}

std::string ServerCore::handle(std::string_view client, std::string_view request,
                               Clock::time_point now) {
  return serve(client, request, now).SerializeAsString();
}

const v1::Response& ServerCore::refuse(std::string_view client, v1::Error::Code code,
                                       const std::string& message) {
  reclaim_lent_messages();
  response_.Clear();
  request_.Clear();
  ++requests_;
  fail(client, code, "", message);
  return response_;
}

void ServerCore::fail(std::string_view client, v1::Error::Code code, const std::string& field,
                      const std::string& message) {
  reclaim_lent_messages();
  ++refused_;
  v1::Error* error = response_.mutable_error();
  error->set_code(code);
  error->set_field(field);
  error->set_message(message);
  log_->warn("refused {} from {}: {} {}{}{}", kind_name(request_), client_tag(client),
             v1::Error::Code_Name(code), message, field.empty() ? "" : " [",
             field.empty() ? "" : field + "]");
}

void ServerCore::dispatch(std::string_view client, Clock::time_point now) {
  switch (request_.payload_case()) {
    case v1::Request::kHello:
      return hello(client, request_.hello());
    case v1::Request::kMake:
      return make(client, request_.make(), now);
    case v1::Request::kReset:
      return reset(client, request_.reset(), now);
    case v1::Request::kStep:
      return step(client, request_.step(), now);
    case v1::Request::kRender:
      return render(client, request_.render(), now);
    case v1::Request::kClose:
      return close(client, request_.close());
    case v1::Request::kPing:
      response_.mutable_ping()->set_payload(request_.ping().payload());
      return;
    case v1::Request::PAYLOAD_NOT_SET:
      break;
  }
  if (!request_.GetReflection()->GetUnknownFields(request_).empty()) {
    throw RequestError(v1::Error::UNIMPLEMENTED, "payload",
                       "this server (svc " + std::string(server_version()) +
                           ") does not know the request kind sent; upgrade the server");
  }
  throw RequestError(v1::Error::INVALID_ARGUMENT, "payload",
                     "the request carries no payload: set one of hello, make, reset, step, "
                     "render, close, ping");
}

void ServerCore::hello(std::string_view client, const v1::HelloRequest& req) {
  constexpr auto kVersion = static_cast<std::uint32_t>(v1::PROTOCOL_VERSION_CURRENT);
  if (req.protocol_version() != kVersion) {
    throw RequestError(
        v1::Error::FAILED_PRECONDITION, "protocol_version",
        "the client speaks protocol version " + std::to_string(req.protocol_version()) +
            ", this server (svc " + std::string(server_version()) + ") speaks protocol version " +
            std::to_string(kVersion) + "; use a client and server built from the same svc.proto");
  }
  v1::HelloResponse* out = response_.mutable_hello();
  out->set_protocol_version(kVersion);
  out->set_server_version(std::string(server_version()));
  limits_.to_proto(out->mutable_limits());
  log_->debug("hello from {} ({})", client_tag(client), req.client_name());
}

void ServerCore::make(std::string_view client, const v1::MakeRequest& req, Clock::time_point now) {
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
  check_make_limits(limits_, handles_, copies, height, width);

  Handle handle;
  handle.owner = std::string(client);
  handle.env =
      std::make_unique<sim::VectorEnv>(config, static_cast<int>(copies), req.seed(), autoreset);
  handle.cells = copies * static_cast<std::uint64_t>(height) * width;
  handle.last_used = now;
  fill_spec(*handle.env, height, width, &handle.spec);
  const Handle& made = handles_.add(std::move(handle));

  v1::MakeResponse* out = response_.mutable_make();
  out->set_handle(made.id);
  *out->mutable_spec() = made.spec;
  log_->info("make handle {} for {}: {} x {}x{} {}, seed {}, autoreset {} ({} handles, {} copies)",
             made.id, client_tag(client), copies, height, width, sim::to_string(config.generator),
             req.seed(), sim::to_string(autoreset), handles_.size(), handles_.copies_total());
}

void ServerCore::reset(std::string_view client, const v1::ResetRequest& req,
                       Clock::time_point now) {
  Handle& handle = handles_.use(req.handle(), client, now);
  std::vector<int> copies;
  copies.reserve(req.copies_size());
  for (std::uint32_t c : req.copies()) {
    copies.push_back(c > static_cast<std::uint32_t>(INT_MAX) ? INT_MAX : static_cast<int>(c));
  }
  std::optional<std::uint64_t> seed;
  if (req.has_seed()) seed = req.seed();
  handle.env->reset(seed, copies);
  encode_batch(*handle.env, response_.mutable_reset()->mutable_batch());
}

void ServerCore::step(std::string_view client, const v1::StepRequest& req, Clock::time_point now) {
  sim::VectorEnv& env = *handles_.use(req.handle(), client, now).env;
  const std::span<const std::uint8_t> actions(
      reinterpret_cast<const std::uint8_t*>(req.actions().data()), req.actions().size());
  env.check_actions(actions);
  v1::Batch* batch = step_result_->mutable_batch();
  const BatchColumns columns = prepare_batch(env, batch);
  pool_.parallel_for(env.size(), env.size() / kCopiesPerPart, [&](int begin, int end) {
    env.step_range(actions, begin, end);
    encode_range(env, begin, end, columns);
  });
  encode_finals(env, batch);
  response_.set_allocated_step(step_result_.release());
}

void ServerCore::render(std::string_view client, const v1::RenderRequest& req,
                        Clock::time_point now) {
  const sim::VectorEnv& env = *handles_.use(req.handle(), client, now).env;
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
  v1::RenderResponse* out = response_.mutable_render();
  out->set_height(static_cast<std::uint32_t>(image.height));
  out->set_width(static_cast<std::uint32_t>(image.width));
  out->set_channels(3);
  out->set_format(format);
  if (format == v1::RENDER_FORMAT_PNG) {
    out->set_data(sim::encode_png(image));
  } else {
    out->set_data(image.rgb.data(), image.rgb.size());
  }
}

void ServerCore::close(std::string_view client, const v1::CloseRequest& req) {
  const ClosedHandle closed = handles_.close(req.handle(), client);
  response_.mutable_close();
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
