// EnvConfig <-> sim::Config, both generated from svc.proto: every protocol field is the
// simulator's setting of the same name with the same default, values survive the round trip,
// and values no simulator configuration can hold are INVALID_ARGUMENT naming the field.
#include "svc/daemon/env_config.h"

#include <catch2/catch.hpp>
#include <cmath>
#include <set>
#include <string>
#include <vector>

#include "svc/daemon/request_error.h"

namespace {

namespace v1 = svc::v1;
using svc::daemon::RequestError;
using svc::daemon::to_proto_config;
using svc::daemon::to_sim_config;

std::string field_of(const v1::EnvConfig& config) {
  try {
    to_sim_config(config);
  } catch (const RequestError& e) {
    return e.field();
  }
  return "";
}

}  // namespace

TEST_CASE("every EnvConfig field is a simulator setting of the same name and default") {
  std::set<std::string> sim_fields;
  for (const auto& f : svc::sim::Config::fields()) sim_fields.insert(std::string(f));
  const svc::sim::Config defaults;
  v1::EnvConfig unset, resolved;
  to_proto_config(to_sim_config(unset), defaults.height, defaults.width, &resolved);
  const auto* descriptor = v1::EnvConfig::descriptor();
  const auto* reflection = resolved.GetReflection();
  for (int i = 0; i < descriptor->field_count(); ++i) {
    const auto& field = *descriptor->field(i);
    INFO(field.name());
    CHECK(sim_fields.count(field.name()) == 1);
    // The unset field's value in force is its documented default (option default_value).
    const double documented = field.options().GetExtension(v1::default_value);
    switch (field.cpp_type()) {
      case google::protobuf::FieldDescriptor::CPPTYPE_UINT32:
        CHECK(reflection->GetUInt32(resolved, &field) == documented);
        CHECK(defaults.get(field.name()) == std::to_string(std::uint32_t(documented)));
        break;
      case google::protobuf::FieldDescriptor::CPPTYPE_DOUBLE:
        CHECK(reflection->GetDouble(resolved, &field) == documented);
        break;
      case google::protobuf::FieldDescriptor::CPPTYPE_ENUM:
        CHECK(reflection->GetEnumValue(resolved, &field) == documented);
        break;
      default:  // map_data: never echoed back
        CHECK_FALSE(reflection->HasField(resolved, &field));
    }
  }
}

TEST_CASE("a configuration survives the trip to the simulator and back") {
  v1::EnvConfig in;
  in.set_height(20);
  in.set_width(30);
  in.set_generator(v1::GENERATOR_ROOMS);
  in.set_view_radius(3);
  in.set_frames(2);
  in.set_observation(v1::OBSERVATION_MODE_CELLS);
  in.set_max_steps(77);
  in.set_collision(v1::COLLISION_BUMP);
  in.set_reward_dirt(1.25);
  in.set_bump_penalty(-0.1);  // not a short binary fraction: to_chars must round-trip it
  in.set_cell_px(5);
  const svc::sim::Config sim = to_sim_config(in);
  CHECK(sim.generator == svc::sim::Generator::kRooms);
  CHECK(sim.observation == svc::sim::ObservationMode::kCells);
  CHECK(sim.collision == svc::sim::Collision::kBump);
  CHECK(sim.bump_penalty == -0.1);
  v1::EnvConfig out;
  to_proto_config(sim, 20, 30, &out);
  CHECK(out.reward_clean() == svc::sim::Config{}.reward_clean);  // unset: the default
  CHECK(out.height() == 20);
  CHECK(out.generator() == v1::GENERATOR_ROOMS);
  CHECK(out.observation() == v1::OBSERVATION_MODE_CELLS);
  CHECK(out.collision() == v1::COLLISION_BUMP);
  CHECK(out.max_steps() == 77);
  CHECK(out.reward_dirt() == 1.25);
  CHECK(out.bump_penalty() == -0.1);
  CHECK(out.cell_px() == 5);
  CHECK_FALSE(out.has_map_data());
  // Every field is set in the answer, map_data aside.
  std::vector<const google::protobuf::FieldDescriptor*> set;
  out.GetReflection()->ListFields(out, &set);
  CHECK(int(set.size()) == v1::EnvConfig::descriptor()->field_count() - 1);
}

TEST_CASE("values no simulator configuration holds name their field") {
  v1::EnvConfig nan;
  nan.set_reward_dirt(std::nan(""));
  CHECK(field_of(nan) == "config.reward_dirt");
  v1::EnvConfig unknown;
  unknown.set_generator(static_cast<v1::Generator>(9));
  CHECK(field_of(unknown) == "config.generator");
  v1::EnvConfig file;
  file.set_generator(v1::GENERATOR_FILE);
  CHECK(field_of(file) == "config.map_data");
  v1::EnvConfig huge;  // past INT_MAX: out of range, not wrapped into it
  huge.set_max_steps(4000000000u);
  CHECK(to_sim_config(huge).max_steps == 2147483647);
  v1::EnvConfig map_only;  // a map without a generator means "this map"
  map_only.set_map_data(
      "########\n#R.....#\n#......#\n#......#\n#......#\n#......#\n#......#\n########\n");
  CHECK(to_sim_config(map_only).generator == svc::sim::Generator::kFile);
}
