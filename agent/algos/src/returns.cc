#include "svc/agent/returns.h"

#include <stdexcept>

namespace svc::agent {

Advantages estimate_advantages(const Rollout& r, double gamma, double lambda) {
  const auto n = static_cast<std::size_t>(r.steps) * static_cast<std::size_t>(r.copies);
  if (r.rewards.size() != n || r.terminated.size() != n || r.truncated.size() != n ||
      r.values.size() != n || r.next_values.size() != n)
    throw std::invalid_argument("estimate_advantages: every array needs steps x copies entries");
  Advantages out;
  out.advantages.resize(n);
  out.returns.resize(n);
  for (int i = 0; i < r.copies; ++i) {
    double running = 0;  // A_{t+1} of this copy
    for (int t = r.steps - 1; t >= 0; --t) {
      const std::size_t k = static_cast<std::size_t>(t) * r.copies + i;
      const bool last = t == r.steps - 1;
      double next_value = 0;
      if (r.terminated[k])
        next_value = 0;
      else if (r.truncated[k] || last)
        next_value = r.next_values[k];
      else
        next_value = r.values[k + static_cast<std::size_t>(r.copies)];
      const double delta = r.rewards[k] + gamma * next_value - r.values[k];
      const bool boundary = r.terminated[k] || r.truncated[k] || last;
      running = delta + (boundary ? 0.0 : gamma * lambda * running);
      out.advantages[k] = static_cast<nn::Scalar>(running);
      out.returns[k] = static_cast<nn::Scalar>(running + r.values[k]);
    }
  }
  return out;
}

std::vector<nn::Scalar> discounted_returns(std::span<const float> rewards, double gamma,
                                           double bootstrap) {
  std::vector<nn::Scalar> g(rewards.size());
  double running = bootstrap;
  for (std::size_t t = rewards.size(); t-- > 0;) {
    running = rewards[t] + gamma * running;
    g[t] = static_cast<nn::Scalar>(running);
  }
  return g;
}

}  // namespace svc::agent
