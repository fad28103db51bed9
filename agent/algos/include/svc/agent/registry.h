// The --algo names of svc-agent and how to make each agent. The built-in agents are
// registered by register_builtin_agents() (builtin_agents.cc); a new agent is one add() there,
// and neither svc-agent nor the tests that train and evaluate every registered agent need
// another change to offer it (docs/agents.md, "Adding an agent").
#pragma once

#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "svc/agent/agent.h"
#include "svc/agent/parameters.h"
#include "svc/v1/svc.pb.h"

namespace svc::agent {

struct AgentOptions {
  v1::EnvSpec spec;        // of one copy: observation shape, actions, configuration
  int num_copies = 1;      // copies the agent acts for at once
  std::uint64_t seed = 0;  // weights, dropout and action sampling
  Parameters parameters;   // --param name=value
};

using AgentFactory = std::function<std::unique_ptr<Agent>(AgentOptions&)>;

class Registry {
 public:
  void add(const std::string& name, const std::string& description, AgentFactory factory);
  void remove(const std::string& name) { entries_.erase(name); }
  // Throws std::invalid_argument for an unknown name (listing the known ones) or a parameter
  // the agent does not take.
  std::unique_ptr<Agent> make(const std::string& name, AgentOptions& options) const;
  bool has(const std::string& name) const { return entries_.count(name) != 0; }
  std::vector<std::string> names() const;
  const std::string& description(const std::string& name) const;

 private:
  struct Entry {
    std::string description;
    AgentFactory factory;
  };
  std::map<std::string, Entry> entries_;
};

// random, reinforce, svc-a2c, a2c, ppo, compass, greedy.
void register_builtin_agents(Registry& registry);

// A registry holding the built-in agents.
Registry& default_registry();

}  // namespace svc::agent
