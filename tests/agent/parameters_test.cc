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
