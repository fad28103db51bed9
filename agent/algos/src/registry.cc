#include "svc/agent/registry.h"

#include <stdexcept>

namespace svc::agent {

void Registry::add(const std::string& name, const std::string& description, AgentFactory factory) {
  entries_[name] = Entry{description, std::move(factory)};
}

std::unique_ptr<Agent> Registry::make(const std::string& name, AgentOptions& options) const {
  auto it = entries_.find(name);
  if (it == entries_.end()) {
    std::string known;
    for (const auto& n : names()) known += (known.empty() ? "" : ", ") + n;
    throw std::invalid_argument("unknown algorithm '" + name + "' (known: " + known + ")");
  }
  auto agent = it->second.factory(options);
  options.parameters.check_all_used(name);
  return agent;
}

std::vector<std::string> Registry::names() const {
  std::vector<std::string> out;
  for (const auto& [k, v] : entries_) out.push_back(k);
  return out;
}

const std::string& Registry::description(const std::string& name) const {
  return entries_.at(name).description;
}

}  // namespace svc::agent
