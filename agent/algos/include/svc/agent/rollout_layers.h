// A network's leading layers' outputs for the samples of a rollout, gathered step by step:
// the actor's from act() (its pass on the step's inputs, with the weights the update will
// use) and the critic's in the learn() slot while the server steps. An update then keeps
// them for its backward pass and runs only the layers after them on the whole rollout
// (nn::Sequential::forward_rest), with the same bits as a pass over the whole: a layer that
// Sequential::layers_by_columns() counts gives a column the same sums in a step's batch as
// in the rollout's. With 16 copies every layer of the learners' plain networks counts, and
// the update's forward pass leaves its path but for the steps acted on with older weights.
#pragma once

#include <span>
#include <vector>

#include "svc/nn/scalar.h"
#include "svc/nn/sequential.h"
#include "svc/nn/sparse.h"

namespace svc::agent {

class RolloutLayers {
 public:
  // Step `step` of a rollout of `steps` x `copies` samples: the leading layers' outputs on its
  // inputs (one column per copy). A different number of layers or sizes starts anew.
  void set(int step, int steps, int copies, std::span<const nn::Matrix> outputs);
  // Computes the first `depth` layers' outputs of the steps among [0, known) not set yet from
  // `states` (step t's copies are columns t x copies ...); depth at most
  // net.layers_by_columns(copies).
  void fill(nn::Sequential& net, const nn::SparseBatch& states, int known, int steps, int copies,
            int depth);
  // Each leading layer's output over the whole rollout.
  std::span<const nn::Matrix> outputs() const { return outputs_; }
  // The weights changed (an update, a checkpoint loaded): every step is to be computed again.
  void clear();

 private:
  void shape(std::span<const nn::Matrix> step_outputs, int steps, int copies);

  std::vector<nn::Matrix> outputs_;
  std::vector<char> set_;  // per step
};

}  // namespace svc::agent
