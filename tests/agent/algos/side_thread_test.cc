// The side thread of the learners' updates: both jobs run, every time, and an exception of
// either reaches the caller after both have finished.
#include "svc/agent/side_thread.h"

#include <catch2/catch.hpp>
#include <chrono>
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

TEST_CASE("SideThread hands over jobs in quick succession and after it has gone to sleep") {
  SideThread side;
  long total = 0;
  for (int call = 0; call < 2000; ++call) side.run([&] { total += call; }, [] {});
  REQUIRE(total == 1999L * 2000 / 2);
  // Long enough for both sides to stop spinning and sleep: the next hand-over wakes it.
  std::this_thread::sleep_for(std::chrono::milliseconds(20));
  int n = 0;
  side.run([&] { ++n; }, [] {});
  // The caller waits past its spin for a long side job.
  side.run([&] { std::this_thread::sleep_for(std::chrono::milliseconds(5)), ++n; }, [] {});
  REQUIRE(n == 2);
}
