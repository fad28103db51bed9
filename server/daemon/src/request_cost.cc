#include "svc/daemon/request_cost.h"

#include <algorithm>

#include "svc/daemon/map_size_guard.h"
#include "svc/sim/config.h"
#include "svc/sim/render.h"

namespace svc::daemon {
namespace {

// Measured on the development machine (wire_bench, sim_bench), rounded up: the estimate
// only has to fall on the right side of kQuickRequestNs.
constexpr std::uint64_t kStepNsPerCopy = 150;  // step, encode, serialize one copy
// A larger observation costs more to compute and write: a third of a ns a byte, 161 ns for
// the default 4 x 11 x 11, ~1 us for memory mode's 26 x 11 x 11, whose steps cost about four
// times as much (sim_bench) and whose replies are six times as large.
constexpr std::uint64_t kObservationBytesPerNs = 3;
constexpr std::uint64_t kCellNs = 5;             // generate (make, reset) or free one cell
constexpr std::uint64_t kRenderNsPerPixel = 30;  // draw and PNG-encode one pixel
constexpr std::uint64_t kMapByteNs = 20;         // parse or decode one byte of a map file

std::uint64_t cells_per_copy(const Handle& handle) {
  return handle.footprint.cells / std::max<std::uint64_t>(1, handle.env->size());
}

// Copies a step is about to reset: those that ended last step (next-step autoreset) and
// those that reach max_steps now (same-step autoreset). Copies that end by terminating in
// this very step cannot be known before it; they end at random times, a few at once.
std::uint64_t resets_due(const sim::VectorEnv& env) {
  std::uint64_t due = 0;
  switch (env.autoreset()) {
    case sim::Autoreset::kNextStep:
      for (int i = 0; i < env.size(); ++i) due += env.terminated()[i] | env.truncated()[i];
      break;
    case sim::Autoreset::kSameStep: {
      const auto max_steps = static_cast<std::uint32_t>(env.config().max_steps);
      for (const auto& info : env.infos()) due += info.steps + 1 >= max_steps;
      break;
    }
    case sim::Autoreset::kDisabled:
      break;
  }
  return due;
}

std::uint64_t make_cost(const v1::MakeRequest& req) {
  const sim::Config defaults;
  std::uint64_t cells =
      std::uint64_t(req.config().has_height() ? req.config().height() : defaults.height) *
      (req.config().has_width() ? req.config().width() : defaults.width);
  std::uint64_t map_ns = 0;
  if (!req.config().map_data().empty()) {
    map_ns = req.config().map_data().size() * kMapByteNs;
    const auto png = png_size(req.config().map_data());
    cells = png ? std::uint64_t(png->height) * png->width : req.config().map_data().size();
  }
  const std::uint64_t copies = std::max<std::uint32_t>(1, req.num_copies());
  // Over the limits it is refused before anything is built, but the estimate need not know.
  return map_ns + std::min<std::uint64_t>(copies, 1u << 20) * cells * kCellNs;
}

}  // namespace

std::uint64_t request_cost_ns(const v1::Request& request, const Handle* handle) {
  switch (request.payload_case()) {
    case v1::Request::kMake:
      return make_cost(request.make());
    case v1::Request::kReset:
      if (!handle) return 0;
      return (request.reset().copies_size() > 0 ? std::uint64_t(request.reset().copies_size())
                                                : std::uint64_t(handle->env->size())) *
             cells_per_copy(*handle) * kCellNs;
    case v1::Request::kStep:
      if (!handle) return 0;
      return std::uint64_t(handle->env->size()) *
                 std::max<std::uint64_t>(kStepNsPerCopy,
                                         handle->env->observation_size() / kObservationBytesPerNs) +
             resets_due(*handle->env) * cells_per_copy(*handle) * kCellNs;
    case v1::Request::kRender: {
      if (!handle) return 0;
      // The map's sides from the spec: before a reset there is no World to ask (the request
      // is then refused, quickly, but the estimate need not know).
      const sim::RenderSize size =
          sim::render_size(handle->env->config(), static_cast<int>(handle->spec.config().height()),
                           static_cast<int>(handle->spec.config().width()));
      return std::uint64_t(size.height) * std::uint64_t(size.width) * kRenderNsPerPixel;
    }
    case v1::Request::kClose:
      return handle ? handle->footprint.cells * kCellNs : 0;
    case v1::Request::kHello:
    case v1::Request::kPing:
    case v1::Request::PAYLOAD_NOT_SET:
      break;
  }
  return 0;
}

}  // namespace svc::daemon
