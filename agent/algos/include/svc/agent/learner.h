// What the learning agents share as Agents: they learn only in training mode, act with a
// sample of their policy or, evaluated with --deterministic, its most likely action, and
// count their gradient updates.
#pragma once

#include <cstdint>

#include "svc/agent/agent.h"

namespace svc::agent {

class Learner : public Agent {
 public:
  bool learns() const final { return true; }
  void set_training(bool training) final { training_ = training; }
  void set_deterministic(bool deterministic) final { deterministic_ = deterministic; }
  std::uint64_t updates() const final { return updates_; }

 protected:
  bool training_ = true, deterministic_ = false;
  std::uint64_t updates_ = 0;
};

}  // namespace svc::agent
