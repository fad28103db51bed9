// svc's own getpid() (process/src/process_id.cc): linked into this test as into svc-server and
// svc-agent, so the getpid() called here is that one.
#include <sys/syscall.h>
#include <sys/wait.h>
#include <unistd.h>

#include <catch2/catch.hpp>
#include <thread>

namespace {

pid_t kernel_pid() {
  return static_cast<pid_t>(syscall(SYS_getpid));
}

}  // namespace

TEST_CASE("getpid gives the process id, the same on every thread") {
  REQUIRE(getpid() == kernel_pid());
  REQUIRE(getpid() == getpid());
  pid_t seen = 0;
  std::thread([&] { seen = getpid(); }).join();
  REQUIRE(seen == kernel_pid());
}

TEST_CASE("getpid in a forked child gives the child's id, and the parent keeps its own") {
  const pid_t parent = getpid();  // read before the fork: the cache is filled
  const pid_t child = fork();
  REQUIRE(child >= 0);
  if (child == 0) {
    // The child reports by its exit status: 0 when its getpid() is its own id, not its parent's.
    const pid_t mine = getpid();
    _exit(mine == kernel_pid() && mine != parent && getppid() == parent ? 0 : 1);
  }
  int status = 0;
  REQUIRE(waitpid(child, &status, 0) == child);
  REQUIRE(WIFEXITED(status));
  REQUIRE(WEXITSTATUS(status) == 0);
  REQUIRE(getpid() == parent);
  REQUIRE(parent == kernel_pid());
}
