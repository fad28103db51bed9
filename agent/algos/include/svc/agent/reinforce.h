// REINFORCE with a learned baseline (Sutton & Barto, 2nd ed., section 13.4): Monte-Carlo
// returns G_t of whole episodes, the policy moved along (G_t - v(s_t)) grad log pi(a_t|s_t)
// and the state-value baseline v regressed on G_t. Updates are batched: once the finished
// episodes hold batch_steps samples, one Adam step for each network. (The book's gamma^t
// factor is left out, as practical implementations do; with gamma 0.99 and short episodes it
// changes little.) An episode cut by the time limit is completed with v(s_T) of its last
// state, since the limit is not part of the task.
//
// The advantages of a batch are normalised to mean 0 and deviation 1 (normalize_advantage).
//
// Parameters: gamma 0.99, policy_lr 1e-3, value_lr 1e-3, batch_steps 512, hidden1 256,
// hidden2 64, ent_coef 0.01, reward_scale 0.1 (learning only, as in a2c), max_grad_norm 1,
// normalize_advantage 1, with_stop 0 (the four moves, as the random walk), onehot 1 and frames 1
// (input encoding: features.h).
#pragma once

#include <vector>

#include "svc/agent/agent.h"
#include "svc/agent/features.h"
#include "svc/agent/registry.h"
#include "svc/nn/adam.h"
#include "svc/nn/rng.h"
#include "svc/nn/sequential.h"

namespace svc::agent {

class Reinforce : public Agent {
 public:
  explicit Reinforce(AgentOptions& options);
  std::string_view algorithm() const override { return "reinforce"; }
  void act(const Observations& observations, std::span<std::uint8_t> actions) override;
  void observe(const Transition& transition) override;
  bool learns() const override { return true; }
  void set_training(bool training) override { training_ = training; }
  std::uint64_t updates() const override { return updates_; }
  void save(nn::CheckpointWriter& writer) override;
  void load(const nn::CheckpointReader& reader) override;

 private:
  void finish_episode(int copy, double bootstrap);
  void update();

  double gamma_, ent_coef_, reward_scale_, max_grad_norm_;
  int batch_steps_;
  bool normalize_;
  nn::Sequential policy_, value_;
  nn::Adam policy_optimizer_, value_optimizer_;
  nn::Rng rng_;
  FeatureSpec features_;
  bool training_ = true;
  std::uint64_t updates_ = 0;

  // The episode in progress of each copy.
  struct Episode {
    std::vector<std::vector<std::uint8_t>> observations;
    std::vector<std::uint8_t> actions;
    std::vector<float> rewards;
  };
  std::vector<Episode> episodes_;
  // Finished episodes waiting for the next update: observation bytes, actions, returns.
  std::vector<std::uint8_t> batch_observations_;
  std::vector<std::uint8_t> batch_actions_;
  std::vector<nn::Scalar> batch_returns_;
  std::size_t observation_size_;
};

}  // namespace svc::agent
