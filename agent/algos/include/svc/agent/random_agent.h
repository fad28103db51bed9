// The random walk of the paper's comparison: uniform over the four moves, or over all five
// actions with STOP (parameter with_stop=1).
#pragma once

#include "svc/agent/agent.h"
#include "svc/agent/registry.h"
#include "svc/nn/rng.h"

namespace svc::agent {

class RandomAgent : public Agent {
 public:
  explicit RandomAgent(AgentOptions& options);
  std::string_view algorithm() const override { return "random"; }
  void act(const Observations& observations, std::span<std::uint8_t> actions) override;

 private:
  nn::Rng rng_;
  std::uint32_t choices_;
};

}  // namespace svc::agent
