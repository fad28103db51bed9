#include "svc/sim/config.h"

#include <catch2/catch.hpp>
#include <cmath>
#include <limits>

#include "svc/sim/error.h"

using svc::sim::Config;
using svc::sim::ConfigError;

namespace {

// The field a ConfigError names, or "" when the configuration is accepted.
std::string rejected_field(const Config& config) {
  try {
    config.validate();
  } catch (const ConfigError& e) {
    return e.field();
  }
  return "";
}

}  // namespace

TEST_CASE("the default configuration is the world's and valid", "[config]") {
  Config c;
  CHECK(rejected_field(c).empty());
  CHECK(c.height == 100);
  CHECK(c.width == 100);
  CHECK(c.view_radius == 5);
  CHECK(c.frames == 4);
  CHECK(c.max_steps == 20000);
  CHECK(c.reward_dirt == 1.0);
  CHECK(c.reward_clean == -0.2);
  CHECK(c.observation_shape() == std::vector<int>{4, 11, 11});
  CHECK(c.observation_size() == 484);
}

TEST_CASE("each invalid field is an error naming it", "[config]") {
  Config c;
  SECTION("size below 8") {
    c.height = 7;
    CHECK(rejected_field(c) == "height");
  }
  SECTION("size above 1024") {
    c.width = 1025;
    CHECK(rejected_field(c) == "width");
  }
  SECTION("radius 0") {
    c.view_radius = 0;
    CHECK(rejected_field(c) == "view_radius");
  }
  SECTION("no frames") {
    c.frames = 0;
    CHECK(rejected_field(c) == "frames");
  }
  SECTION("max_steps 0") {
    c.max_steps = 0;
    CHECK(rejected_field(c) == "max_steps");
  }
  SECTION("cell_px too large") {
    c.cell_px = 65;
    CHECK(rejected_field(c) == "cell_px");
  }
  SECTION("non-finite reward") {
    c.reward_dirt = std::numeric_limits<double>::quiet_NaN();
    CHECK(rejected_field(c) == "reward_dirt");
    c.reward_dirt = 1;
    c.bump_penalty = -std::numeric_limits<double>::infinity();
    CHECK(rejected_field(c) == "bump_penalty");
  }
  SECTION("paper thresholds out of order") {
    c.paper_clean_above = 3.0;
    CHECK(rejected_field(c) == "paper_clean_above");
  }
  SECTION("file generator without a map") {
    c.generator = svc::sim::Generator::kFile;
    CHECK(rejected_field(c) == "map_data");
  }
}

TEST_CASE("fields are set and read by name", "[config]") {
  Config c;
  c.set("height", "12");
  c.set("generator", "rooms");
  c.set("collision", "bump");
  c.set("observation", "cells");
  c.set("reward_clean", "-0.5");
  CHECK(c.height == 12);
  CHECK(c.generator == svc::sim::Generator::kRooms);
  CHECK(c.collision == svc::sim::Collision::kBump);
  CHECK(c.observation == svc::sim::ObservationMode::kCells);
  CHECK(c.reward_clean == -0.5);
  CHECK(c.get("generator") == "rooms");
  CHECK(c.get("reward_clean") == "-0.5");
  for (const auto& f : Config::fields()) CHECK_NOTHROW(c.get(f));
}

TEST_CASE("bad names and values given by name are errors naming the field", "[config]") {
  Config c;
  auto field_of = [&](const char* name, const char* value) {
    try {
      c.set(name, value);
    } catch (const ConfigError& e) {
      return e.field();
    }
    return std::string();
  };
  CHECK(field_of("hieght", "12") == "hieght");
  CHECK(field_of("generator", "maze") == "generator");
  CHECK(field_of("height", "twelve") == "height");
  CHECK(field_of("height", "12x") == "height");
  CHECK(field_of("reward_dirt", "") == "reward_dirt");
  CHECK(field_of("collision", "wrap") == "collision");
}

TEST_CASE("observation shapes follow the mode", "[config]") {
  Config c;
  c.observation = svc::sim::ObservationMode::kRgb;
  CHECK(c.observation_shape() == std::vector<int>{11, 11, 3});
  CHECK(c.observation_high() == 255);
  c.observation = svc::sim::ObservationMode::kCells;
  c.view_radius = 2;
  c.frames = 3;
  CHECK(c.observation_shape() == std::vector<int>{3, 5, 5});
  CHECK(c.observation_high() == 5);
}
