// SVC-A2C, the paper's agent, reconstructed from its text (section IV-B).
//
// Networks: svc_a2c_networks.h. After every step each copy's tuple (state, action - the
// sampled one, one-hot, or with replay_sampled 0 the probabilities - reward, next state,
// end) goes to the replay memory, and one batch from it
// trains both networks:
//   critic: y = r + gamma * Q_target(s', pi_target(s'))  (y = r at the end), MSE on
//           Q(s, p_stored);
//   actor:  along dQ(s, p)/dp at p = pi(s) - the critic's gradient "looking to input_120" -
//           back through the softmax into the actor's weights (DDPG on the probability
//           simplex, as in the Keras actor-critic tutorial the paper follows);
//   targets: model target <- tau * model + (1 - tau) * model target (the paper's "model
//           target ... has a learning rate much smaller").
// The action is sampled from pi(s) (plus explore_eps, below, in training).
// "end" is a terminal state only: a truncated episode's last tuple bootstraps as usual.
//
// Departures from the literal paper, each a parameter (its value for the paper in brackets):
// - replay_sampled 1 [0]: the memory keeps the executed (sampled) action as a one-hot vertex
//   of the simplex beside the state, as DDPG keeps the executed action; the critic learns
//   Q(s, e_a), a value per action. With the probabilities alone [0] the critic can tell
//   actions apart only through how the probabilities vary, and the actor collapses onto one
//   direction (measured: dirt_cleaned 0.41 against the random walk's 0.46).
// - critic_vertices 1 [0]: Q(s, p) for the target and the actor's gradient is the critic's
//   linear extension off the vertices, sum_a p_a Q(s, e_a) (one state pass, five action
//   inputs); dQ/dp is then the vector of action values. [0]: the network evaluated at p
//   itself, where a critic trained on vertices only extrapolates.
// - input_centre 0.5 [0]: the grey input scaled to [0, 1] minus 0.5 (still the grey frames).
// - explore_eps 0.1 [0], warmup 2000 [256]: while training, a uniform move (never STOP,
//   which ends the episode at -dirt left) with probability explore_eps, and always until
//   the memory holds `warmup` tuples, so the critic sees every action before the actor moves;
//   without it the critic's initial bias picks one direction and the actor follows it.
// - ent_coef 0.03 [0]: an entropy bonus on the actor against the same collapse.
// - with_stop 0 [1]: the four moves, as the other learners and the random walk. STOP ends
//   the episode at -1 per dirt cell left: thousands of reward units on a 100 x 100 map, and
//   an actor still exploring draws it within a few hundred steps.
// - onehot 1 [0], frames 1: the newest frame's cell kinds, one-hot (features.h), instead of
//   the four grey frames: on grey levels dirt (150) lies between robot (76) and visited
//   (226) and a network must carve it out before it sees a goal. With dropout 0 the input
//   is sparse (one-hot, or the memory observation's encoding) and the first layer adds one
//   weight column per non-zero input.
// Others: gamma 0.95, actor_lr 1e-4, critic_lr 1e-3 (Adam, as Keras' default optimiser),
// tau 0.01, batch 128, replay_ratio 1 (samples trained per step of a copy: a batch of 128
// every 128 steps over all copies, trained in learn() while the server steps; the paper
// trains a batch of 32 after every step of its one copy, replay_ratio 32), memory 50000,
// dropout 0.4,
// reward_scale 0.1. The learning test trains with dropout 0 and actor_lr 3e-4: the paper's
// dropout 0.4 learns too slowly for a CI budget.
#pragma once

#include <memory>
#include <vector>

#include "svc/agent/agent.h"
#include "svc/agent/features.h"
#include "svc/agent/learner.h"
#include "svc/agent/registry.h"
#include "svc/agent/replay_memory.h"
#include "svc/agent/svc_a2c_networks.h"
#include "svc/nn/adam.h"
#include "svc/nn/rng.h"

namespace svc::agent {

class SvcA2c : public Learner {
 public:
  explicit SvcA2c(AgentOptions& options);
  std::string_view algorithm() const override { return "svc-a2c"; }
  void act(const Observations& observations, std::span<std::uint8_t> actions) override;
  void observe(const Transition& transition) override;
  void learn() override;
  enum class ReplayAction { kSampled, kProbabilities };

  void save(nn::CheckpointWriter& writer) override;
  void load(const nn::CheckpointReader& reader) override;

 private:
  // The networks' input for a batch of observations: sparse one-hot, or dense (grey
  // levels, centred; or one-hot through the input dropout).
  struct Input {
    bool sparse = false;
    nn::Matrix dense;
    nn::SparseBatch batch;
  };
  template <class Observation>
  void encode(int count, Observation observation, Input& input) const;
  template <class F>
  static nn::Matrix with(const Input& input, F&& f) {
    return input.sparse ? f(input.batch) : f(input.dense);
  }
  void train_batch();

  SvcA2cArchitecture arch_;
  double gamma_, tau_, ent_coef_, reward_scale_;
  int batch_size_, warmup_;
  double replay_ratio_;
  ReplayAction replay_action_;
  bool vertices_;
  double explore_eps_, input_centre_;
  nn::Rng rng_;
  FeatureSpec features_;
  bool sparse_;
  nn::Sequential actor_, target_actor_;
  SvcA2cCritic critic_, target_critic_;
  nn::Adam actor_optimizer_, critic_optimizer_;
  ReplayMemory memory_;
  nn::Matrix last_probabilities_;        // of the last act(), one column per copy
  Input acting_, states_, next_states_;  // reused from call to call
  double training_credit_ = 0;           // samples of training earned and not yet spent
};

}  // namespace svc::agent
