// A network's first-layer output for the samples of a rollout, gathered step by step: the
// actor's from act() (its pass on the step's inputs, with the weights the update will use)
// and the critic's in the learn() slot while the server steps. An update then runs only the
// rest of the network on the whole rollout (nn::Sequential::forward_rest), with the same bits
// as a pass over the whole - the first layer sums each column on its own - and most of the
// first layer, the largest part of a pass over a sparse input, is off its path.
#pragma once

#include <vector>

#include "svc/nn/scalar.h"
#include "svc/nn/sequential.h"
#include "svc/nn/sparse.h"

namespace svc::agent {

class RolloutFirstLayer {
 public:
  // Step `step` of a rollout of `steps` x `copies` samples is `columns` (one per copy).
  void set(int step, int steps, int copies, const nn::Matrix& columns);
  // Computes the steps among [0, known) not set yet from `states` (step t's copies are
  // columns t x copies ...).
  void fill(const nn::Sequential& net, const nn::SparseBatch& states, int known, int steps,
            int copies);
  const nn::Matrix& output() const { return output_; }
  // The weights changed (an update, a checkpoint loaded): every step is to be computed again.
  void clear();

 private:
  void shape(Eigen::Index rows, int steps, int copies);

  nn::Matrix output_;
  std::vector<char> set_;  // per step
};

}  // namespace svc::agent
