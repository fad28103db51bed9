// What the learning agents share as Agents: they learn only in training mode, act with a
// sample of their policy or, evaluated, as ActionChoice says (--deterministic, --temperature), and
// count their gradient updates.
#pragma once

#include <cstdint>

#include "svc/agent/agent.h"

namespace svc::agent {

class Learner : public Agent {
 public:
  bool learns() const final { return true; }
  void set_training(bool training) final { training_ = training; }
  void set_action_choice(const ActionChoice& choice) final { choice_ = choice; }
  std::uint64_t updates() const final { return updates_; }

 protected:
  bool training_ = true;
  ActionChoice choice_;
  std::uint64_t updates_ = 0;
};

}  // namespace svc::agent
