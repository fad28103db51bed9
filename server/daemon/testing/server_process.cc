#include "server_process.h"

#include <fcntl.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <thread>
#include <zmq.hpp>

#include "svc/v1/svc.pb.h"

namespace svc::testing {
namespace {

std::string read_file(const std::string& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

std::string make_temp_dir() {
  std::string pattern = (std::filesystem::temp_directory_path() / "svc-server-XXXXXX").string();
  if (!mkdtemp(pattern.data())) throw std::runtime_error("cannot make a temporary directory");
  return pattern;
}

}  // namespace

bool ping_server(const std::string& endpoint, std::chrono::milliseconds within) {
  zmq::context_t context(1);
  zmq::socket_t socket(context, zmq::socket_type::dealer);
  socket.set(zmq::sockopt::linger, 0);
  socket.connect(endpoint);
  v1::Request request;
  request.set_request_id(1);
  request.mutable_ping();
  const std::string bytes = request.SerializeAsString();
  socket.send(zmq::buffer(bytes), zmq::send_flags::dontwait);
  zmq::pollitem_t items[] = {{socket.handle(), 0, ZMQ_POLLIN, 0}};
  zmq::poll(items, 1, within);
  if (!(items[0].revents & ZMQ_POLLIN)) return false;
  zmq::message_t reply;
  if (!socket.recv(reply, zmq::recv_flags::dontwait)) return false;
  v1::Response response;
  return response.ParseFromArray(reply.data(), static_cast<int>(reply.size())) &&
         response.has_ping();
}

ServerProcess::ServerProcess(std::string binary, std::vector<std::string> args, int port,
                             std::chrono::milliseconds ready_within)
    : binary_(std::move(binary)), dir_(make_temp_dir()) {
  log_path_ = dir_ + "/server.log";
  const std::string endpoint_file = dir_ + "/endpoint";
  std::vector<std::string> argv = {binary_, "--bind",
                                   "tcp://127.0.0.1:" + (port ? std::to_string(port) : "*"),
                                   "--endpoint-file", endpoint_file};
  argv.insert(argv.end(), args.begin(), args.end());
  const std::string metrics_file = dir_ + "/metrics";
  const bool metrics = std::find(args.begin(), args.end(), "--metrics") != args.end();
  if (metrics && std::find(args.begin(), args.end(), "--metrics-endpoint-file") == args.end()) {
    argv.insert(argv.end(), {"--metrics-endpoint-file", metrics_file});
  }
  std::vector<char*> cargv;
  for (auto& a : argv) cargv.push_back(a.data());
  cargv.push_back(nullptr);
  const pid_t parent = getpid();
  pid_ = fork();
  if (pid_ < 0) throw std::runtime_error("fork failed");
  if (pid_ == 0) {
    // Never outlive the test or benchmark that started us.
    prctl(PR_SET_PDEATHSIG, SIGKILL);
    if (getppid() != parent) _exit(127);
    const int fd = ::open(log_path_.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    if (fd >= 0) {
      dup2(fd, STDOUT_FILENO);
      dup2(fd, STDERR_FILENO);
    }
    execv(cargv[0], cargv.data());
    _exit(127);
  }
  const auto deadline = std::chrono::steady_clock::now() + ready_within;
  while (!std::filesystem::exists(endpoint_file)) {
    if (!running() || std::chrono::steady_clock::now() > deadline) {
      const std::string why = running() ? "did not bind in time" : "exited";
      kill();
      throw std::runtime_error(binary_ + " " + why + "; its log:\n" + log());
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  std::string endpoint = read_file(endpoint_file);
  while (!endpoint.empty() && std::isspace(static_cast<unsigned char>(endpoint.back()))) {
    endpoint.pop_back();
  }
  endpoint_ = endpoint;
  // Written before the endpoint file.
  if (metrics) {
    metrics_address_ = read_file(metrics_file);
    while (!metrics_address_.empty() &&
           std::isspace(static_cast<unsigned char>(metrics_address_.back()))) {
      metrics_address_.pop_back();
    }
  }
  port_ = std::stoi(endpoint_.substr(endpoint_.rfind(':') + 1));
  while (!ping_server(endpoint_, std::chrono::milliseconds(500))) {
    if (!running() || std::chrono::steady_clock::now() > deadline) {
      kill();
      throw std::runtime_error(binary_ + " does not answer a ping on " + endpoint_ +
                               "; its log:\n" + log());
    }
  }
}

ServerProcess::~ServerProcess() {
  if (pid_ > 0) stop(std::chrono::seconds(5));
  std::error_code ignored;
  std::filesystem::remove_all(dir_, ignored);
}

bool ServerProcess::running() {
  if (pid_ <= 0) return false;
  int status = 0;
  const pid_t r = waitpid(pid_, &status, WNOHANG);
  if (r == 0) return true;
  if (r == pid_) status_ = status;
  pid_ = -1;
  return false;
}

int ServerProcess::wait(std::chrono::milliseconds within) {
  const auto deadline = std::chrono::steady_clock::now() + within;
  while (running()) {
    if (std::chrono::steady_clock::now() > deadline) return INT32_MIN;
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  return WIFEXITED(status_) ? WEXITSTATUS(status_) : -WTERMSIG(status_);
}

int ServerProcess::stop(std::chrono::milliseconds grace) {
  if (pid_ <= 0) return WIFEXITED(status_) ? WEXITSTATUS(status_) : -WTERMSIG(status_);
  ::kill(pid_, SIGTERM);
  const int code = wait(grace);
  if (code != INT32_MIN) return code;
  ::kill(pid_, SIGKILL);
  return wait(std::chrono::seconds(10));
}

void ServerProcess::kill() {
  if (pid_ <= 0) return;
  ::kill(pid_, SIGKILL);
  wait(std::chrono::seconds(10));
}

std::string ServerProcess::log() const {
  return read_file(log_path_);
}

}  // namespace svc::testing
