// What the memory observation's compass alone is worth, with no learning: a move that starts
// a shortest known path to the nearest known dirt, else one to the nearest frontier, else
// STOP. The learners on the compass are measured against it: a learner that only learned to
// follow the compass cleans as this does. Among several such moves (tie_break): 0 uniformly
// at random (the default), 1 the first in action order, 2 the move made last if it is one of
// them (else the first): what a fixed rule buys over chance.
#pragma once

#include <vector>

#include "svc/agent/agent.h"
#include "svc/agent/features.h"
#include "svc/agent/registry.h"
#include "svc/nn/rng.h"

namespace svc::agent {

class CompassAgent : public Agent {
 public:
  // std::invalid_argument unless the observation is the memory one with memory_compass=1.
  explicit CompassAgent(AgentOptions& options);
  std::string_view algorithm() const override { return "compass"; }
  void act(const Observations& observations, std::span<std::uint8_t> actions) override;

 private:
  nn::Rng rng_;
  FeatureSpec features_;  // where compass_actions() finds the compass
  int tie_break_;
  std::vector<std::uint8_t> last_;  // per copy, the last action (tie_break 2)
};

}  // namespace svc::agent
