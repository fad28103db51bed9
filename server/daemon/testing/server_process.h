// A svc-server run as a child process, for tests and benchmarks: started on a free loopback
// port (or a given one), ready once it answers a ping, stopped with SIGTERM when done, and
// killed with the parent if the parent dies first.
#pragma once

#include <sys/types.h>

#include <chrono>
#include <string>
#include <vector>

namespace svc::testing {

class ServerProcess {
 public:
  // Runs `binary --bind tcp://127.0.0.1:<port> <args...>`; port 0 lets the server pick a free
  // one. Throws std::runtime_error (with the server's log) when it is not ready in `ready_within`.
  explicit ServerProcess(std::string binary, std::vector<std::string> args = {}, int port = 0,
                         std::chrono::milliseconds ready_within = std::chrono::seconds(30));
  ~ServerProcess();
  ServerProcess(const ServerProcess&) = delete;
  ServerProcess& operator=(const ServerProcess&) = delete;

  const std::string& endpoint() const { return endpoint_; }
  // HOST:PORT of the server's metrics when `args` has --metrics, empty otherwise.
  const std::string& metrics_address() const { return metrics_address_; }
  int port() const { return port_; }
  pid_t pid() const { return pid_; }
  bool running();

  // SIGTERM, then SIGKILL after `grace`. Returns the exit code, or -signal when killed.
  int stop(std::chrono::milliseconds grace = std::chrono::seconds(10));
  // SIGKILL at once, as a crash would.
  void kill();

  // What the server wrote to stderr so far.
  std::string log() const;

 private:
  int wait(std::chrono::milliseconds within);

  std::string binary_;
  std::string dir_;
  std::string log_path_;
  std::string endpoint_;
  std::string metrics_address_;
  int port_ = 0;
  pid_t pid_ = -1;
  int status_ = 0;
};

// True when a Request{ping} to `endpoint` is answered within `within`.
bool ping_server(const std::string& endpoint, std::chrono::milliseconds within);

}  // namespace svc::testing
