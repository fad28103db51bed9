// SVC-A2C, the paper's agent, reconstructed from its text (section IV-B).
//
// Networks: svc_a2c_networks.h. After every step each copy's tuple (state, action
// probabilities, reward, next state, end) goes to the replay memory, and one batch from it
// trains both networks:
//   critic: y = r + gamma * Q_target(s', pi_target(s'))  (y = r at the end), MSE on
//           Q(s, p_stored);
//   actor:  along dQ(s, p)/dp at p = pi(s) - the critic's gradient "looking to input_120" -
//           back through the softmax into the actor's weights (DDPG on the probability
//           simplex, as in the Keras actor-critic tutorial the paper follows);
//   targets: model target <- tau * model + (1 - tau) * model target (the paper's "model
//           target ... has a learning rate much smaller").
// The action is sampled from pi(s), so the policy's own randomness is the exploration.
// "end" is a terminal state only: a truncated episode's last tuple bootstraps as usual.
//
// Parameters: gamma 0.95, actor_lr 1e-4, critic_lr 1e-3 (Adam, as Keras' default optimiser),
// tau 0.01, batch 32, memory 50000, warmup 256 tuples before training, train_every 1 (vector
// steps per batch), dropout 0.4, ent_coef 0 (the paper has none; a small value keeps the
// policy from collapsing onto one direction, the failure the paper reports), reward_scale 0.1.
#pragma once

#include <memory>
#include <vector>

#include "svc/agent/agent.h"
#include "svc/agent/registry.h"
#include "svc/agent/replay_memory.h"
#include "svc/agent/svc_a2c_networks.h"
#include "svc/nn/adam.h"
#include "svc/nn/rng.h"

namespace svc::agent {

class SvcA2c : public Agent {
 public:
  explicit SvcA2c(AgentOptions& options);
  std::string_view algorithm() const override { return "svc-a2c"; }
  void act(const Observations& observations, std::span<std::uint8_t> actions) override;
  void observe(const Transition& transition) override;
  enum class ReplayAction { kSampled, kProbabilities };

  bool learns() const override { return true; }
  void set_training(bool training) override { training_ = training; }
  std::uint64_t updates() const override { return updates_; }
  void save(nn::CheckpointWriter& writer) override;
  void load(const nn::CheckpointReader& reader) override;

 private:
  void train_batch();
  void centre(nn::Matrix& features) const;

  SvcA2cArchitecture arch_;
  double gamma_, tau_, ent_coef_, reward_scale_;
  int batch_size_, warmup_, train_every_;
  ReplayAction replay_action_;
  bool vertices_;
  double explore_eps_, input_centre_;
  nn::Rng rng_;
  nn::Sequential actor_, target_actor_;
  SvcA2cCritic critic_, target_critic_;
  nn::Adam actor_optimizer_, critic_optimizer_;
  ReplayMemory memory_;
  nn::Matrix last_probabilities_;  // of the last act(), one column per copy
  bool training_ = true;
  std::uint64_t updates_ = 0, vector_steps_ = 0;
};

}  // namespace svc::agent
