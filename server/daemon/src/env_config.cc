#include "svc/daemon/env_config.h"

#include <cctype>
#include <charconv>
#include <climits>
#include <cmath>
#include <cstdlib>
#include <string>
#include <vector>

#include "svc/daemon/request_error.h"
#include "svc/sim/action.h"
#include "svc/sim/error.h"

namespace svc::daemon {
namespace {

using google::protobuf::EnumDescriptor;
using google::protobuf::FieldDescriptor;

// The one EnvConfig field that is not the simulator's text setting of the same name: the map
// travels as bytes, and the server reads no paths.
constexpr std::string_view kMapData = "map_data";

RequestError bad_config(const FieldDescriptor& field, const std::string& message) {
  return RequestError(v1::Error::INVALID_ARGUMENT, "config." + field.name(), message);
}

// GENERATOR_, OBSERVATION_MODE_, COLLISION_: what the values of an enum share.
std::string enum_prefix(const EnumDescriptor& e) {
  std::string prefix = e.value(0)->name();
  for (int i = 1; i < e.value_count(); ++i) {
    const std::string& name = e.value(i)->name();
    std::size_t n = 0;
    while (n < prefix.size() && n < name.size() && prefix[n] == name[n]) ++n;
    prefix.resize(n);
  }
  return prefix.substr(0, prefix.rfind('_') + 1);
}

std::string lower(std::string s) {
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

std::string upper(std::string s) {
  for (char& c : s) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
  return s;
}

// A set field's value as the simulator's text setting: a number, or an enum value's name
// without its prefix in lower case (GENERATOR_ROOMS -> "rooms"). Empty: keep the default.
std::string sim_text(const v1::EnvConfig& in, const FieldDescriptor& field) {
  const auto* r = in.GetReflection();
  switch (field.cpp_type()) {
    case FieldDescriptor::CPPTYPE_UINT32: {
      // uint32 on the wire, int in the simulator: a value past INT_MAX must stay out of
      // range rather than wrap into it.
      const std::uint32_t v = r->GetUInt32(in, &field);
      return std::to_string(v > INT_MAX ? INT_MAX : v);
    }
    case FieldDescriptor::CPPTYPE_DOUBLE: {
      const double v = r->GetDouble(in, &field);
      if (!std::isfinite(v)) throw bad_config(field, field.name() + " must be a finite number");
      char buf[32];
      const auto end = std::to_chars(buf, buf + sizeof buf, v).ptr;
      return std::string(buf, end);
    }
    case FieldDescriptor::CPPTYPE_ENUM: {
      const EnumDescriptor& e = *field.enum_type();
      const int number = r->GetEnumValue(in, &field);
      if (number == 0) return "";  // *_UNSPECIFIED: the default
      const auto* value = e.FindValueByNumber(number);
      const std::string prefix = enum_prefix(e);
      if (!value) {
        std::string choices;
        for (int i = 1; i < e.value_count(); ++i)
          choices += (i > 1 ? ", " : "") + e.value(i)->name();
        throw bad_config(
            field, "unknown " + field.name() + " " + std::to_string(number) + "; use " + choices);
      }
      return lower(value->name().substr(prefix.size()));
    }
    default:
      throw bad_config(field, "cannot be set by this server");
  }
}

// The simulator's text setting back into the proto field of the same name.
void set_from_text(const FieldDescriptor& field, const std::string& text, v1::EnvConfig* out) {
  const auto* r = out->GetReflection();
  switch (field.cpp_type()) {
    case FieldDescriptor::CPPTYPE_UINT32:
      r->SetUInt32(out, &field, static_cast<std::uint32_t>(std::stoul(text)));
      break;
    case FieldDescriptor::CPPTYPE_DOUBLE:
      r->SetDouble(out, &field, std::strtod(text.c_str(), nullptr));
      break;
    case FieldDescriptor::CPPTYPE_ENUM: {
      const EnumDescriptor& e = *field.enum_type();
      const auto* value = e.FindValueByName(enum_prefix(e) + upper(text));
      if (value) r->SetEnumValue(out, &field, value->number());
      break;
    }
    default:
      break;
  }
}

}  // namespace

// Every EnvConfig field but map_data is the simulator's setting of the same name (svc.proto
// and sim::Config agree on the names, tested in tests/server/daemon): the mapping is derived
// from the descriptor, so a new field needs no change here.
sim::Config to_sim_config(const v1::EnvConfig& in) {
  sim::Config c;
  std::vector<const FieldDescriptor*> fields;
  in.GetReflection()->ListFields(in, &fields);
  for (const FieldDescriptor* field : fields) {
    if (field->name() == kMapData) continue;
    const std::string text = sim_text(in, *field);
    if (text.empty()) continue;
    try {
      c.set(field->name(), text);
    } catch (const sim::ConfigError& e) {
      throw bad_config(*field, e.what());
    }
  }
  if (in.has_map_data()) {
    c.map_data = in.map_data();
    // A map sent without a generator can only mean "use this map".
    if (!in.has_generator()) c.generator = sim::Generator::kFile;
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
  const auto* descriptor = v1::EnvConfig::descriptor();
  for (int i = 0; i < descriptor->field_count(); ++i) {
    const FieldDescriptor& field = *descriptor->field(i);
    if (field.name() != kMapData) set_from_text(field, c.get(field.name()), out);
  }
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
