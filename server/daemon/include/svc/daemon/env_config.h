// The environment configuration between the wire and the simulator: proto EnvConfig to
// sim::Config (unset fields keep their defaults), and back, every field resolved, for the
// spec a make answers with. Both are generated from svc.proto's EnvConfig (svc/v1/
// vocabulary.h), so the conversion is field by field, enums by their numbers.
#pragma once

#include "svc/sim/config.h"
#include "svc/sim/vector_env.h"
#include "svc/v1/svc.pb.h"

namespace svc::daemon {

// Throws RequestError(INVALID_ARGUMENT, "config.<name>") for a value no sim::Config can hold
// (an unknown enum number, a NaN); ranges are left to sim::Config::validate(). The server
// never reads a path from the wire: a file map comes only as `map_data`.
sim::Config to_sim_config(const v1::EnvConfig& config);

// Every field set, map_data left out; height and width are the world's, which a file map fixes.
void to_proto_config(const sim::Config& config, int height, int width, v1::EnvConfig* out);

// Throws RequestError(INVALID_ARGUMENT, "autoreset") for an unknown mode.
sim::Autoreset to_sim_autoreset(v1::AutoresetMode mode);
v1::AutoresetMode to_proto_autoreset(sim::Autoreset mode);

// What a handle over `env` serves; height and width are the world's (a file map fixes them).
void fill_spec(const sim::VectorEnv& env, int height, int width, v1::EnvSpec* out);

}  // namespace svc::daemon
