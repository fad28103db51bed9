#include "svc/agent/rollout_layers.h"

#include <algorithm>
#include <stdexcept>

namespace svc::agent {

void RolloutLayers::shape(std::span<const nn::Matrix> step_outputs, int steps, int copies) {
  const Eigen::Index cols = static_cast<Eigen::Index>(steps) * copies;
  bool same =
      outputs_.size() == step_outputs.size() && set_.size() == static_cast<std::size_t>(steps);
  for (std::size_t i = 0; same && i < outputs_.size(); ++i)
    same = outputs_[i].rows() == step_outputs[i].rows() && outputs_[i].cols() == cols;
  if (same) return;
  outputs_.resize(step_outputs.size());
  for (std::size_t i = 0; i < outputs_.size(); ++i)
    outputs_[i].resize(step_outputs[i].rows(), cols);
  set_.assign(static_cast<std::size_t>(steps), 0);
}

void RolloutLayers::set(int step, int steps, int copies, std::span<const nn::Matrix> outputs) {
  if (step < 0 || step >= steps || outputs.empty())
    throw std::invalid_argument("rollout layers: a step outside the rollout, or no layer");
  for (const auto& m : outputs)
    if (m.cols() != copies) throw std::invalid_argument("rollout layers: not one column a copy");
  shape(outputs, steps, copies);
  for (std::size_t i = 0; i < outputs.size(); ++i)
    outputs_[i].middleCols(static_cast<Eigen::Index>(step) * copies, copies) = outputs[i];
  set_[static_cast<std::size_t>(step)] = 1;
}

void RolloutLayers::fill(nn::Sequential& net, const nn::SparseBatch& states, int known, int steps,
                         int copies, int depth) {
  for (int t = 0; t < known; ++t)
    if (outputs_.size() != static_cast<std::size_t>(depth) ||
        set_.size() != static_cast<std::size_t>(steps) || !set_[static_cast<std::size_t>(t)])
      set(t, steps, copies, net.forward_leading(states, t * copies, copies, depth));
}

void RolloutLayers::clear() {
  std::fill(set_.begin(), set_.end(), 0);
}

}  // namespace svc::agent
