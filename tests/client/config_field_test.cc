// set_config_field: the configuration by field name and text, as command lines give it.
#include <catch2/catch.hpp>

#include "svc/client/client.h"

namespace v1 = svc::v1;

TEST_CASE("numbers and enum short names set EnvConfig fields by name") {
  v1::EnvConfig c;
  svc::set_config_field(c, "height", "12");
  svc::set_config_field(c, "reward_dirt", "0.5");
  svc::set_config_field(c, "generator", "rooms");
  svc::set_config_field(c, "collision", "Bump");
  svc::set_config_field(c, "observation", "GRAY");
  CHECK(c.height() == 12);
  CHECK(c.reward_dirt() == 0.5);
  CHECK(c.generator() == v1::GENERATOR_ROOMS);
  CHECK(c.collision() == v1::COLLISION_BUMP);
  CHECK(c.observation() == v1::OBSERVATION_MODE_GRAY);
  CHECK_FALSE(c.has_width());
  svc::set_config_field(c, "generator", "GENERATOR_PAPER");
  CHECK(c.generator() == v1::GENERATOR_PAPER);
  svc::set_config_field(c, "observation", "3");
  CHECK(c.observation() == v1::OBSERVATION_MODE_CELLS);
  svc::set_config_field(c, "observation", "memory");
  svc::set_config_field(c, "memory_levels", "2");
  CHECK(c.observation() == v1::OBSERVATION_MODE_MEMORY);
  CHECK(c.memory_levels() == 2);
  CHECK(svc::parse_autoreset_mode("next_step") == v1::AUTORESET_MODE_NEXT_STEP);
  CHECK(svc::parse_autoreset_mode("Same_Step") == v1::AUTORESET_MODE_SAME_STEP);
  CHECK(svc::parse_autoreset_mode("disabled") == v1::AUTORESET_MODE_DISABLED);
}

TEST_CASE("unknown fields and bad values are invalid_argument naming the field") {
  v1::EnvConfig c;
  const auto message = [&](const std::string& name, const std::string& value) {
    try {
      svc::set_config_field(c, name, value);
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string("accepted");
  };
  CHECK_THAT(message("hieght", "3"), Catch::Contains("hieght") && Catch::Contains("height"));
  CHECK_THAT(message("height", "-3"), Catch::Contains("config.height"));
  CHECK_THAT(message("height", "12x"), Catch::Contains("config.height"));
  CHECK_THAT(message("height", "99999999999"), Catch::Contains("config.height"));
  CHECK_THAT(message("reward_dirt", "lots"), Catch::Contains("config.reward_dirt"));
  CHECK_THAT(message("generator", "maze"), Catch::Contains("GENERATOR_ROOMS"));
  CHECK_THAT(message("map_file", "/no/such/map.txt"), Catch::Contains("map_file"));
  CHECK_THAT(message("map_file", "/tmp"), Catch::Contains("'/tmp' is a directory, not a map"));
  CHECK_THAT(message("map_file", "/dev/null"), Catch::Contains("'/dev/null' is empty"));
  CHECK_THROWS_AS(svc::parse_autoreset_mode("sometimes"), std::invalid_argument);
  CHECK_FALSE(c.has_height());
}
