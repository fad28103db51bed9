#include "svc/daemon/env_config.h"

#include <algorithm>
#include <climits>
#include <cmath>
#include <cstdint>
#include <string>
#include <string_view>

#include "svc/daemon/request_error.h"
#include "svc/sim/action.h"
#include "svc/sim/error.h"

namespace svc::daemon {
namespace {

RequestError bad_config(std::string_view field, const std::string& message) {
  return RequestError(v1::Error::INVALID_ARGUMENT, "config." + std::string(field), message);
}

// An enum field's number as the simulator's value (the same numbers), or INVALID_ARGUMENT
// listing the values there are.
template <class E>
E sim_value(std::string_view field, int number) {
  std::string choices;
  for (const auto& v : sim::enum_values<E>()) {
    if (static_cast<int>(v.value) == number) return v.value;
    choices += (choices.empty() ? "" : ", ") + std::string(v.name);
  }
  throw bad_config(field, "unknown " + std::string(field) + " " + std::to_string(number) +
                              "; use one of " + choices);
}

}  // namespace

// Field by field, as svc.proto's EnvConfig and sim::Config are generated from one list
// (svc/v1/vocabulary.h): no text between them, and a new field needs no change here.
sim::Config to_sim_config(const v1::EnvConfig& in) {
  sim::Config c;
  // uint32 on the wire, int in the simulator: a value past INT_MAX must stay out of range
  // rather than wrap into it (validate() then names it).
#define SVC_INTEGER(name, default_value, low, high) \
  if (in.has_##name()) c.name = static_cast<int>(std::min<std::uint32_t>(in.name(), INT_MAX));
#define SVC_REAL(name, default_value)                                                         \
  if (in.has_##name()) {                                                                      \
    if (!std::isfinite(in.name())) throw bad_config(#name, #name " must be a finite number"); \
    c.name = in.name();                                                                       \
  }
  // *_UNSPECIFIED (0) is the default.
#define SVC_ENUM(name, type, default_constant) \
  if (in.has_##name() && in.name() != 0) c.name = sim_value<sim::type>(#name, in.name());
  SVC_V1_CONFIG_INTEGERS(SVC_INTEGER)
  SVC_V1_CONFIG_REALS(SVC_REAL)
  SVC_V1_CONFIG_ENUMS(SVC_ENUM)
#undef SVC_INTEGER
#undef SVC_REAL
#undef SVC_ENUM
  if (in.has_map_data()) {
    c.map_data = in.map_data();
    // A map sent without a generator can only mean "use this map"; with another generator
    // it would be ignored, and the client would play maps it never asked for.
    if (!in.has_generator() || in.generator() == 0)
      c.generator = sim::Generator::kFile;
    else if (c.generator != sim::Generator::kFile)
      throw RequestError(v1::Error::INVALID_ARGUMENT, "config.map_data",
                         "map_data is a map for GENERATOR_FILE, but config.generator names "
                         "another generator, which would ignore it: drop one of the two");
  }
  if (c.generator == sim::Generator::kFile && c.map_data.empty()) {
    throw RequestError(v1::Error::INVALID_ARGUMENT, "config.map_data",
                       "GENERATOR_FILE needs the map itself in map_data (PNG or text map bytes); "
                       "the server reads no files");
  }
  return c;
}

void to_proto_config(const sim::Config& c, int height, int width, v1::EnvConfig* out) {
  out->Clear();
#define SVC_INTEGER(name, default_value, low, high) \
  out->set_##name(static_cast<std::uint32_t>(c.name));
#define SVC_REAL(name, default_value) out->set_##name(c.name);
#define SVC_ENUM(name, type, default_constant) out->set_##name(static_cast<v1::type>(c.name));
  SVC_V1_CONFIG_INTEGERS(SVC_INTEGER)
  SVC_V1_CONFIG_REALS(SVC_REAL)
  SVC_V1_CONFIG_ENUMS(SVC_ENUM)
#undef SVC_INTEGER
#undef SVC_REAL
#undef SVC_ENUM
  out->set_height(static_cast<std::uint32_t>(height));
  out->set_width(static_cast<std::uint32_t>(width));
}

sim::Autoreset to_sim_autoreset(v1::AutoresetMode mode) {
  switch (mode) {
    case v1::AUTORESET_MODE_UNSPECIFIED:
    case v1::AUTORESET_MODE_NEXT_STEP:
      return sim::Autoreset::kNextStep;
    case v1::AUTORESET_MODE_SAME_STEP:
      return sim::Autoreset::kSameStep;
    case v1::AUTORESET_MODE_DISABLED:
      return sim::Autoreset::kDisabled;
    default:
      throw RequestError(v1::Error::INVALID_ARGUMENT, "autoreset",
                         "unknown autoreset mode " + std::to_string(mode) +
                             "; use AUTORESET_MODE_NEXT_STEP, _SAME_STEP or _DISABLED");
  }
}

v1::AutoresetMode to_proto_autoreset(sim::Autoreset mode) {
  switch (mode) {
    case sim::Autoreset::kNextStep:
      return v1::AUTORESET_MODE_NEXT_STEP;
    case sim::Autoreset::kSameStep:
      return v1::AUTORESET_MODE_SAME_STEP;
    case sim::Autoreset::kDisabled:
      return v1::AUTORESET_MODE_DISABLED;
  }
  return v1::AUTORESET_MODE_NEXT_STEP;
}

void fill_spec(const sim::VectorEnv& env, int height, int width, v1::EnvSpec* out) {
  out->Clear();
  const sim::Config& c = env.config();
  for (int d : c.observation_shape()) out->add_observation_shape(static_cast<std::uint32_t>(d));
  out->set_observation_dtype(v1::DTYPE_UINT8);
  out->set_observation_low(0);
  out->set_observation_high(static_cast<std::uint32_t>(c.observation_high()));
  out->set_num_actions(sim::kNumActions);
  for (std::string_view name : sim::kActionNames) out->add_action_names(std::string(name));
  out->set_reward_min(env.env(0).reward_min());
  out->set_reward_max(env.env(0).reward_max());
  out->set_max_steps(static_cast<std::uint32_t>(c.max_steps));
  out->set_num_copies(static_cast<std::uint32_t>(env.size()));
  out->set_autoreset(to_proto_autoreset(env.autoreset()));
  to_proto_config(c, height, width, out->mutable_config());
  out->set_seed(env.seed());
}

}  // namespace svc::daemon
