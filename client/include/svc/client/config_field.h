// The environment's configuration from text, as command lines give it, so that every tool
// (svc-agent, the examples) takes the same names and values, svc.proto's, without a flag of
// its own per field.
#pragma once

#include <string>

#include "svc/v1/svc.pb.h"

namespace svc {

// Sets an EnvConfig field by its name in svc.proto ("height", "generator"), the value as
// text ("12", "rooms", "bump", "0.5"). Throws std::invalid_argument naming the field.
// Enum values may be given in full ("GENERATOR_ROOMS"), by their short name in any case
// ("rooms", "Bump", "gray") or by number. The extra name "map_file" reads a map file on this
// machine into map_data (the server never reads files).
void set_config_field(v1::EnvConfig& config, const std::string& name, const std::string& value);

// An autoreset mode by name as set_config_field takes enums: "next_step", "same_step",
// "disabled" or the full AUTORESET_MODE_ names. Throws std::invalid_argument.
v1::AutoresetMode parse_autoreset_mode(const std::string& value);

}  // namespace svc
