// The side thread of the learners' updates: both jobs run, every time, and an exception of
// either reaches the caller after both have finished.
#include "svc/agent/side_thread.h"

#include <catch2/catch.hpp>
#include <stdexcept>
#include <thread>

using svc::agent::SideThread;

TEST_CASE("SideThread runs both jobs, the side one on another thread, call after call") {
  SideThread side;
  for (int call = 0; call < 200; ++call) {
    int a = 0, b = 0;
    std::thread::id where;
    side.run([&] { a = call + 1, where = std::this_thread::get_id(); }, [&] { b = call + 2; });
    REQUIRE(a == call + 1);
    REQUIRE(b == call + 2);
    REQUIRE(where != std::this_thread::get_id());
  }
}

TEST_CASE("SideThread rethrows either job's exception once both are done, and goes on") {
  SideThread side;
  bool here_ran = false;
  REQUIRE_THROWS_WITH(side.run([] { throw std::runtime_error("side"); }, [&] { here_ran = true; }),
                      "side");
  REQUIRE(here_ran);
  bool side_ran = false;
  REQUIRE_THROWS_WITH(side.run([&] { side_ran = true; }, [] { throw std::runtime_error("here"); }),
                      "here");
  REQUIRE(side_ran);
  int n = 0;
  side.run([&] { ++n; }, [] {});
  REQUIRE(n == 1);
}
