#include "agent_process.h"

#include <fcntl.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <thread>

namespace svc::agent::test {

AgentProcess::AgentProcess(const std::vector<std::string>& args) : AgentProcess({}, args) {}

AgentProcess::AgentProcess(const std::vector<std::string>& launcher,
                           const std::vector<std::string>& args) {
  static int count = 0;
  log_path_ =
      (std::filesystem::temp_directory_path() /
       ("svc_agent_process_" + std::to_string(::getpid()) + "_" + std::to_string(count++) + ".log"))
          .string();
  std::vector<std::string> argv = launcher;
  argv.push_back(SVC_AGENT_BINARY);
  argv.insert(argv.end(), args.begin(), args.end());
  std::vector<char*> cargv;
  for (auto& a : argv) cargv.push_back(a.data());
  cargv.push_back(nullptr);
  pid_ = ::fork();
  if (pid_ < 0) throw std::runtime_error("fork failed");
  if (pid_ == 0) {
    ::prctl(PR_SET_PDEATHSIG, SIGKILL);  // never outlive the test
    const int fd = ::open(log_path_.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    ::dup2(fd, STDOUT_FILENO);
    ::dup2(fd, STDERR_FILENO);
    ::execv(cargv[0], cargv.data());
    ::_exit(127);
  }
}

AgentProcess::~AgentProcess() {
  if (!code_) {
    ::kill(pid_, SIGKILL);
    wait(std::chrono::seconds(10));
  }
  std::error_code ignored;
  std::filesystem::remove(log_path_, ignored);
}

std::string AgentProcess::output() const {
  std::ifstream in(log_path_);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

void AgentProcess::signal(int sig) {
  if (!code_) ::kill(pid_, sig);
}

std::optional<int> AgentProcess::wait(std::chrono::milliseconds within) {
  const auto end = std::chrono::steady_clock::now() + within;
  while (!code_) {
    int status = 0;
    if (::waitpid(pid_, &status, WNOHANG) == pid_) {
      code_ = WIFEXITED(status) ? WEXITSTATUS(status) : -WTERMSIG(status);
      break;
    }
    if (std::chrono::steady_clock::now() > end) break;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  return code_;
}

}  // namespace svc::agent::test
