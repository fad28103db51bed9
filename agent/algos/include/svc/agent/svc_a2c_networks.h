// The networks of SVC-A2C as the paper draws them (Figures 5 and 6).
//
// Actor:  state -> dropout 0.4 -> dense 512 ReLU -> dropout 0.4 -> dense 32 ReLU
//               -> dense 5 softmax (the action probabilities).
// Critic: state -> dropout 0.4 -> dense 512 ReLU -> dropout 0.4 -> dense 32 ReLU  --+
//         probabilities ("input_120") -> dense 32 sigmoid ---------------------- add --> dense 5
//
// Dropout 0 leaves the dropout layers out, so that the first layer is a Dense one that also
// takes sparse (one-hot) input.
//
// Two choices the paper leaves open, made here:
// - The merge is an element-wise sum. Both branches end in 32 units, and the Keras
//   actor-critic tutorial the paper follows merges its state and action branches with
//   Add(); a concatenation would have needed a layer the paper does not draw.
// - The 5 linear outputs are read as one value per action, q(s, .), and the critic's value
//   of (s, p) is their expectation under p: Q(s, p) = sum_a p_a q_a. The replay memory keeps
//   the probabilities, not the action taken, so the best a critic can learn is
//   E_{a~p}[r + gamma V(s')] = sum_a p_a Q(s, a): linear in p, exactly this form. Its
//   gradient with respect to p, which trains the actor, is then q(s, .) plus the part through
//   the sigmoid branch: "raise the probability of the actions the critic rates higher".
#pragma once

#include <cstdint>
#include <vector>

#include "svc/nn/layer.h"
#include "svc/nn/rng.h"
#include "svc/nn/sequential.h"

namespace svc::agent {

struct SvcA2cArchitecture {
  int inputs = 4 * 11 * 11;  // the 4 stacked grey frames, flattened
  int actions = 5;
  double dropout = 0.4;
  int hidden1 = 512;
  int hidden2 = 32;
};

nn::Sequential make_svc_a2c_actor(const SvcA2cArchitecture& arch, nn::Rng& rng,
                                  std::uint64_t dropout_seed);

class SvcA2cCritic {
 public:
  SvcA2cCritic(const SvcA2cArchitecture& arch, nn::Rng& rng, std::uint64_t dropout_seed);

  // Q(s, p) for each column: states (inputs x N, dense or sparse), probabilities
  // (actions x N) -> 1 x N.
  template <class States>
  nn::Matrix forward(const States& states, const nn::Matrix& probabilities, nn::Mode mode);
  // Q(s, e_a) for every action a at once (actions x N): the value of each simplex vertex,
  // the executed one-hot action a. Prediction only (no backward); the state branch runs once.
  template <class States>
  nn::Matrix vertex_values(const States& states, nn::Mode mode);
  // The per-action values q(s, .) of the last forward (actions x N).
  const nn::Matrix& action_values() const { return q_; }
  // Adds the parameter gradients of d(sum_i g_i Q_i) and returns its gradient with respect to
  // the probabilities (actions x N). The state's gradient is never needed, so not computed.
  nn::Matrix backward(const nn::Matrix& grad_value);

  std::vector<nn::Parameter> parameters();
  void zero_grad();
  void reseed_dropout(std::uint64_t seed) { state_branch_.reseed_dropout(seed); }

  nn::Sequential& state_branch() { return state_branch_; }
  nn::Sequential& action_branch() { return action_branch_; }
  nn::Sequential& head() { return head_; }

 private:
  nn::Sequential state_branch_, action_branch_, head_;
  nn::Matrix probabilities_, q_;
};

}  // namespace svc::agent
