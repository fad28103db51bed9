// svc's getpid(): the process id read from the kernel once, and again in a child after fork().
// Linked into svc-server, svc-agent and agent_bench (process/CMakeLists.txt), where it replaces
// libc's for the whole program, libzmq included.
//
// Why: libzmq compares getpid() with the id it saved, to notice use after fork(), on every
// send, receive and wait of its internal mailboxes: about nine times a round trip on each
// side. glibc (since 2.25) makes each a system call, ~1 us on the machine the wire was
// measured on (a VM whose kernel isolates its page tables without PCID, so every entry into
// it also flushes the TLB): ~5 % of a 256-copy step's round trip on the server's side, and
// of a learner's training rate (docs/performance.md, Wire).
//
// glibc gave up its own cache because clone() without exec left a child with its parent's id.
// These programs start processes only through fork() (the handler below forgets the id in the
// child) and their threads share the id, so the cache is always right in them.
#include <pthread.h>
#include <sys/syscall.h>
#include <unistd.h>

#include <atomic>

namespace {

std::atomic<pid_t> g_pid{0};  // 0: not read yet

void forget_pid() {
  g_pid.store(0, std::memory_order_relaxed);
}

const int g_registered = pthread_atfork(nullptr, nullptr, forget_pid);

}  // namespace

extern "C" pid_t getpid() noexcept {
  pid_t pid = g_pid.load(std::memory_order_relaxed);
  if (pid == 0) {
    pid = static_cast<pid_t>(syscall(SYS_getpid));
    g_pid.store(pid, std::memory_order_relaxed);
  }
  return pid;
}
