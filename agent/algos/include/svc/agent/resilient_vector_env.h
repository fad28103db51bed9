// A vector environment that outlives its servers, for training runs: a RemoteVectorEnv over
// one or several servers (same-step autoreset) that, when a server stops answering (no reply
// within the client's deadline) or no longer knows its handle (it was restarted), waits for
// the servers to answer again, makes every handle again and goes on with new episodes.
//
// The episodes in flight are lost with the server; step() then returns a null step in
// which every copy's episode ends truncated where the agent last saw it: reward 0, the last
// observation again as where the action led (final_observations), the new episodes' first
// observations as observations, and dropped() true, so a driver does not count those
// episodes as finished. A learner thus closes each cut episode as at a time limit
// (bootstrapping from its last state) and never joins two episodes; the cost is one
// zero-reward sample per copy and loss of the server.
#pragma once

#include <atomic>
#include <chrono>
#include <cstdint>
#include <functional>
#include <memory>
#include <span>
#include <stdexcept>
#include <string>
#include <vector>

#include "svc/client/client.h"
#include "svc/client/remote_vector_env.h"

namespace svc::agent {

// The servers did not come back within Recovery::wait (or waiting was switched off).
class ServerLostError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct Recovery {
  // How long to wait for the servers after a failure; zero: fail at once.
  std::chrono::milliseconds wait{std::chrono::seconds(300)};
  std::chrono::milliseconds progress_every{std::chrono::seconds(5)};
  std::function<void(const std::string&)> log;     // one line per event, no newline
  const std::atomic<bool>* interrupted = nullptr;  // stops the waiting (std::runtime_error)
};

class ResilientVectorEnv {
 public:
  // Makes the copies at once; a server that does not answer now is an error, not a wait.
  ResilientVectorEnv(const std::vector<std::string>& endpoints, const ClientOptions& options,
                     const v1::EnvConfig& config, int num_copies, std::uint64_t seed,
                     Recovery recovery = {});
  ~ResilientVectorEnv();

  int num_copies() const { return num_copies_; }
  const v1::EnvSpec& spec() const { return spec_; }
  std::size_t observation_size() const { return observation_size_; }

  // Resets every copy (copy i: seed + i), waiting out a failure like step().
  const Batch& reset(std::uint64_t seed);
  const Batch& step(std::span<const std::uint8_t> actions);
  // step() in two halves, as RemoteVectorEnv's, so the caller computes while the servers
  // step; a failure in either half is waited out in receive_step(). One receive_step()
  // follows each send_step().
  void send_step(std::span<const std::uint8_t> actions);
  const Batch& receive_step();

  bool dropped() const { return dropped_; }  // the last step() was a null step
  std::uint64_t dropped_episodes() const { return dropped_episodes_; }
  std::uint64_t reconnects() const { return reconnects_; }

 private:
  std::unique_ptr<RemoteVectorEnv> make_env();
  // Waits for the servers and makes the handles again, then resets them with `seed`.
  const Batch& recover(const std::string& cause, std::uint64_t seed);
  void remember(const Batch& batch);
  void require_env() const;
  void log(const std::string& line) const;

  std::vector<std::unique_ptr<Client>> clients_;
  v1::EnvConfig config_;
  int num_copies_;
  std::uint64_t make_seed_;
  Recovery recovery_;
  std::unique_ptr<RemoteVectorEnv> env_;
  v1::EnvSpec spec_;
  std::size_t observation_size_ = 0;

  std::uint64_t reset_seed_ = 0, steps_since_reset_ = 0;
  std::vector<std::uint8_t> last_observations_;  // what the agent acts on next
  std::vector<Info> last_infos_;
  Batch null_;
  std::string send_failure_;  // why the last send_step() failed, if it did
  bool dropped_ = false;
  std::uint64_t dropped_episodes_ = 0, reconnects_ = 0;
};

}  // namespace svc::agent
