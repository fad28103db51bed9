#include "svc/agent/rollout_first_layer.h"

#include <algorithm>
#include <stdexcept>

namespace svc::agent {

void RolloutFirstLayer::shape(Eigen::Index rows, int steps, int copies) {
  const Eigen::Index cols = static_cast<Eigen::Index>(steps) * copies;
  if (output_.rows() == rows && output_.cols() == cols &&
      set_.size() == static_cast<std::size_t>(steps))
    return;
  output_.resize(rows, cols);
  set_.assign(static_cast<std::size_t>(steps), 0);
}

void RolloutFirstLayer::set(int step, int steps, int copies, const nn::Matrix& columns) {
  if (columns.cols() != copies || step < 0 || step >= steps)
    throw std::invalid_argument("rollout first layer: a step outside the rollout");
  shape(columns.rows(), steps, copies);
  output_.middleCols(static_cast<Eigen::Index>(step) * copies, copies) = columns;
  set_[static_cast<std::size_t>(step)] = 1;
}

void RolloutFirstLayer::fill(const nn::Sequential& net, const nn::SparseBatch& states, int known,
                             int steps, int copies) {
  for (int t = 0; t < known; ++t)
    if (set_.size() != static_cast<std::size_t>(steps) || !set_[static_cast<std::size_t>(t)])
      set(t, steps, copies, net.forward_first(states, t * copies, copies));
}

void RolloutFirstLayer::clear() {
  std::fill(set_.begin(), set_.end(), 0);
}

}  // namespace svc::agent
