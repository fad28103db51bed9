// svc-agent run as a child process, its stdout and stderr captured in a file, for the tests
// that kill it or its server.
#pragma once

#include <sys/types.h>

#include <chrono>
#include <optional>
#include <string>
#include <vector>

namespace svc::agent::test {

class AgentProcess {
 public:
  explicit AgentProcess(const std::vector<std::string>& args);  // svc-agent args...
  // svc-agent run by another program, e.g. {"qemu-x86_64", "-cpu", "Haswell"}.
  AgentProcess(const std::vector<std::string>& launcher, const std::vector<std::string>& args);
  ~AgentProcess();  // SIGKILL if still running
  AgentProcess(const AgentProcess&) = delete;
  AgentProcess& operator=(const AgentProcess&) = delete;

  std::string output() const;
  void signal(int sig);
  // The exit code (or -signal), or nothing when still running after `within`.
  std::optional<int> wait(std::chrono::milliseconds within);

 private:
  std::string log_path_;
  pid_t pid_ = -1;
  std::optional<int> code_;
};

}  // namespace svc::agent::test
