#include "svc/agent/parameters.h"

#include <catch2/catch.hpp>

using svc::agent::Parameters;

TEST_CASE("Parameters: defaults, given values, typos and the round trip through text") {
  Parameters p;
  p.set("lr=0.5");
  p.set("hiden=3");
  REQUIRE(p.number("lr", 1.0) == 0.5);
  REQUIRE(p.integer("hidden", 7) == 7);
  REQUIRE_THROWS_WITH(p.check_all_used("a2c"), Catch::Contains("hiden"));
  const Parameters q = Parameters::parse(p.text());
  REQUIRE(q.given().at("lr") == "0.5");
  REQUIRE(q.given().at("hidden") == "7");
  REQUIRE_THROWS_AS(p.set("novalue"), std::invalid_argument);
  Parameters bad;
  bad.set("lr=abc");
  REQUIRE_THROWS_AS(bad.number("lr", 1), std::invalid_argument);
}

TEST_CASE("Parameters refuse non-finite numbers, integers out of range, and name them") {
  Parameters p;
  for (const char* text : {"nan", "inf", "-inf", "NaN"}) {
    p.set("lr", text);
    CHECK_THROWS_WITH(p.number("lr", 1), Catch::Contains("lr") && Catch::Contains("finite"));
  }
  p.set("hidden2=3000000000");
  CHECK_THROWS_WITH(p.integer("hidden2", 64),
                    Catch::Contains("hidden2") && Catch::Contains("outside the integers"));
  p.set("hidden1=0");
  CHECK_THROWS_WITH(p.integer_in("hidden1", 256, 1, 65536),
                    Catch::Contains("hidden1: 0 is not between 1 and 65536"));
  p.set("hidden1=300");
  CHECK(p.integer_in("hidden1", 256, 1, 65536) == 300);
  CHECK(p.integer_in("coarse_hidden", 64, 1, 65536) == 64);  // the default is in range
}
