// The side thread of the learners' updates: both jobs run, every time, and an exception of
// either reaches the caller after both have finished; a job started alone (start, wait) runs
// while the caller goes on.
#include "svc/agent/side_thread.h"

#include <atomic>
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

TEST_CASE(
    "SideThread::start returns at once, the job runs on while the caller works, wait joins it") {
  SideThread side;
  std::atomic<bool> release{false};
  std::atomic<int> stage{0};
  side.start([&] {
    stage = 1;
    while (!release) std::this_thread::yield();  // runs until the caller lets it end
    stage = 2;
  });
  while (stage.load() == 0) std::this_thread::yield();  // start() returned with the job running
  REQUIRE(stage == 1);
  release = true;
  side.wait();
  REQUIRE(stage == 2);
  // A failing job's exception comes out of wait(), and the thread takes the next job.
  side.start([] { throw std::runtime_error("update"); });
  REQUIRE_THROWS_WITH(side.wait(), "update");
  int n = 0;
  side.start([&] { ++n; });
  side.wait();
  side.run([&] { ++n; }, [] {});
  REQUIRE(n == 2);
}
