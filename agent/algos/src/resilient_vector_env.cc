#include "svc/agent/resilient_vector_env.h"

#include <algorithm>
#include <cstdio>
#include <numeric>
#include <thread>

#include "svc/agent/continuation_seed.h"

namespace svc::agent {
namespace {

using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point t) {
  return std::chrono::duration<double>(Clock::now() - t).count();
}

// What a lost or restarted server looks like to a client; anything else is a real error.
bool server_lost(const std::exception& e) {
  if (dynamic_cast<const TimeoutError*>(&e)) return true;
  const auto* s = dynamic_cast<const ServerError*>(&e);
  return s && s->code() == v1::Error::NOT_FOUND;
}

std::string endpoints_text(const std::vector<std::unique_ptr<Client>>& clients) {
  std::string s;
  for (const auto& c : clients) s += (s.empty() ? "" : ", ") + c->endpoint();
  return s;
}

}  // namespace

ResilientVectorEnv::ResilientVectorEnv(const std::vector<std::string>& endpoints,
                                       const ClientOptions& options, const v1::EnvConfig& config,
                                       int num_copies, std::uint64_t seed, Recovery recovery)
    : config_(config), num_copies_(num_copies), make_seed_(seed), recovery_(std::move(recovery)) {
  if (endpoints.empty()) throw std::invalid_argument("no server to connect to (--connect)");
  if (num_copies < 1) throw std::invalid_argument("--envs must be at least 1");
  for (const auto& e : endpoints) clients_.push_back(std::make_unique<Client>(e, options));
  env_ = make_env();
  spec_ = env_->spec();
  observation_size_ = env_->observation_size();
}

ResilientVectorEnv::~ResilientVectorEnv() = default;

std::unique_ptr<RemoteVectorEnv> ResilientVectorEnv::make_env() {
  std::vector<Client*> raw;
  for (const auto& c : clients_) raw.push_back(c.get());
  // Same-step autoreset: an ended copy's last observation arrives beside the new first one,
  // which is what bootstrapping a truncated episode (and the null step) needs.
  return std::make_unique<RemoteVectorEnv>(raw, config_, num_copies_, make_seed_,
                                           v1::AUTORESET_MODE_SAME_STEP);
}

void ResilientVectorEnv::log(const std::string& line) const {
  if (recovery_.log) recovery_.log(line);
}

void ResilientVectorEnv::remember(const Batch& b) {
  last_observations_.assign(b.observations.begin(), b.observations.end());
  last_infos_.assign(b.infos.begin(), b.infos.end());
}

void ResilientVectorEnv::require_env() const {
  if (!env_) throw ServerLostError("the server was lost earlier: this environment is closed");
}

const Batch& ResilientVectorEnv::reset(std::uint64_t seed) {
  require_env();
  reset_seed_ = seed;
  steps_since_reset_ = 0;
  try {
    const Batch& b = env_->reset(seed);
    remember(b);
    return b;
  } catch (const std::exception& e) {
    if (!server_lost(e)) throw;
    return recover(e.what(), seed);
  }
}

const Batch& ResilientVectorEnv::step(std::span<const std::uint8_t> actions) {
  send_step(actions);
  return receive_step();
}

void ResilientVectorEnv::send_step(std::span<const std::uint8_t> actions) {
  require_env();
  dropped_ = false;
  send_failure_.clear();
  try {
    env_->send_step(actions);
  } catch (const std::exception& e) {
    if (!server_lost(e)) throw;
    send_failure_ = e.what();
  }
}

const Batch& ResilientVectorEnv::receive_step() {
  require_env();
  std::string cause = send_failure_;
  if (cause.empty()) {
    try {
      const Batch& b = env_->receive_step();
      steps_since_reset_ += static_cast<std::uint64_t>(num_copies_);
      remember(b);
      return b;
    } catch (const std::exception& e) {
      if (!server_lost(e)) throw;
      cause = e.what();
    }
  }
  // The cut episodes end where the agent last saw them (the class comment).
  const std::vector<std::uint8_t> cut_observations = last_observations_;
  const std::vector<Info> cut_infos = last_infos_;
  const Batch& fresh = recover(cause, continuation_seed(reset_seed_, steps_since_reset_));
  null_ = fresh;
  std::fill(null_.rewards.begin(), null_.rewards.end(), 0.0f);
  std::fill(null_.terminated.begin(), null_.terminated.end(), 0);
  std::fill(null_.truncated.begin(), null_.truncated.end(), 1);
  null_.final_copies.resize(static_cast<std::size_t>(num_copies_));
  std::iota(null_.final_copies.begin(), null_.final_copies.end(), 0);
  null_.final_observations = cut_observations;
  null_.final_infos = cut_infos;
  dropped_ = true;
  dropped_episodes_ += static_cast<std::uint64_t>(num_copies_);
  char line[160];
  std::snprintf(line, sizeof line, "%d episodes in flight dropped (%llu in this session)",
                num_copies_, static_cast<unsigned long long>(dropped_episodes_));
  log(line);
  return null_;
}

const Batch& ResilientVectorEnv::recover(const std::string& cause, std::uint64_t seed) {
  const double wait_s = std::chrono::duration<double>(recovery_.wait).count();
  const std::string servers = endpoints_text(clients_);
  if (recovery_.wait.count() <= 0)
    throw ServerLostError("lost the server (" + cause + "); not waiting for it (--server-wait 0)");
  char line[512];
  std::snprintf(line, sizeof line, "lost the server (%s): waiting up to %g s for %s", cause.c_str(),
                wait_s, servers.c_str());
  log(line);
  const auto start = Clock::now();
  auto last_progress = start;
  // The old handles are closed first (a dead server costs one deadline), so a server that
  // stayed up does not keep copies nobody steps.
  env_.reset();
  std::string last_error = cause;
  for (;;) {
    if (recovery_.interrupted && recovery_.interrupted->load())
      throw std::runtime_error("interrupted while waiting for the server (" + servers + ")");
    try {
      env_ = make_env();
      // The agent was built for this spec; a server that came back with another is an error.
      if (env_->spec().SerializeAsString() != spec_.SerializeAsString())
        throw std::runtime_error(
            "the server came back with another environment: " + env_->spec().ShortDebugString() +
            ", was " + spec_.ShortDebugString());
      const Batch& b = env_->reset(seed);
      ++reconnects_;
      reset_seed_ = seed;
      steps_since_reset_ = 0;
      remember(b);
      std::snprintf(line, sizeof line, "server back after %.1f s: %d copies made again",
                    seconds_since(start), num_copies_);
      log(line);
      return b;
    } catch (const std::exception& e) {
      env_.reset();
      if (!server_lost(e)) throw;
      last_error = e.what();
    }
    const double waited = seconds_since(start);
    if (waited >= wait_s) {
      std::snprintf(line, sizeof line, "%s did not come back within %g s (last error: %s)",
                    servers.c_str(), wait_s, last_error.c_str());
      throw ServerLostError(line);
    }
    if (Clock::now() - last_progress >= recovery_.progress_every) {
      last_progress = Clock::now();
      std::snprintf(line, sizeof line, "still waiting for %s: %.0f s of %g s", servers.c_str(),
                    waited, wait_s);
      log(line);
    }
    // A dead server already cost a deadline; a refused connection returns at once.
    std::this_thread::sleep_for(std::chrono::milliseconds(200));
  }
}

}  // namespace svc::agent
