// REINFORCE with a learned baseline (Sutton & Barto, 2nd ed., section 13.4): Monte-Carlo
// returns G_t, the policy moved along (G_t - v(s_t)) grad log pi(a_t|s_t) and the
// state-value baseline v regressed on G_t. (The book's gamma^t factor is left out, as
// practical implementations do.) An episode cut by the time limit is completed with v(s_T)
// of its last state, since the limit is not part of the task.
//
// Bounded memory, many updates: a step's return is final once its episode has ended or
// `horizon` later rewards are known - then the rest, weighted gamma^horizon (4e-5 for 0.99
// and 1000), is completed with the baseline's value. Each copy therefore keeps at most
// 2 x horizon steps, whatever the episode length, and finished samples wait in a pool that
// learn() trains on one mini-batch of batch_steps at a time (one Adam step for each
// network), while the server steps. The advantages of a mini-batch are normalised to mean 0
// and deviation 1 (normalize_advantage).
//
// Parameters: gamma 0.99, horizon 1000, policy_lr 1e-4 and ent_coef 0.02 (the whole-batch
// REINFORCE's 1e-3 and 0.01 collapsed onto pushing walls after ~6 M steps of 100 x 100 maps,
// once many mini-batches follow one another on the same episodes), value_lr 1e-3,
// batch_steps 512, hidden1 256, hidden2 64 (coarse_hidden 64 for the memory input),
// reward_scale 0.1 (learning only, as in a2c), max_grad_norm 1, normalize_advantage 1,
// with_stop 0 (the four moves, as the random walk), frames 1 (the one-hot or memory input of
// features.h), mask_walls 1 (moves into a wall the window shows get probability 0, as in
// a2c: action_mask.h).
#pragma once

#include <vector>

#include "svc/agent/action_shaping.h"
#include "svc/agent/agent.h"
#include "svc/agent/features.h"
#include "svc/agent/learner.h"
#include "svc/agent/registry.h"
#include "svc/nn/adam.h"
#include "svc/nn/rng.h"
#include "svc/nn/sequential.h"
#include "svc/nn/sparse.h"

namespace svc::agent {

class Reinforce : public Learner {
 public:
  explicit Reinforce(AgentOptions& options);
  std::string_view algorithm() const override { return "reinforce"; }
  void act(const Observations& observations, std::span<std::uint8_t> actions) override;
  void observe(const Transition& transition) override;
  void learn() override;
  void save(nn::CheckpointWriter& writer) override;
  void load(const nn::CheckpointReader& reader) override;

  // Steps held for the returns not yet final, over all copies (bounded by 2 x horizon each).
  std::size_t pending_steps() const;
  // The final returns of the samples waiting for a mini-batch, oldest first.
  std::span<const nn::Scalar> waiting_returns() const;
  // The baseline's estimate v(s) of one observation.
  double value(std::span<const std::uint8_t> observation);

 private:
  // The steps of one copy's episode whose returns are not final yet.
  struct Pending {
    std::vector<std::uint8_t> observations;  // observation_size_ bytes per step
    std::vector<std::uint8_t> actions;
    std::vector<float> rewards;
  };
  // Moves the first `count` steps of `p` to the pool, their returns completed by
  // `bootstrap` after the last of p's steps.
  void finish(Pending& p, std::size_t count, double bootstrap);
  void update();

  double gamma_, ent_coef_, reward_scale_, max_grad_norm_;
  int horizon_, batch_steps_;
  bool normalize_;
  nn::Sequential policy_, value_;
  nn::Adam policy_optimizer_, value_optimizer_;
  nn::Rng rng_;
  FeatureSpec features_;
  std::size_t observation_size_;
  nn::SparseBatch acting_, one_;
  ActionShaping shaping_;  // mask_walls, when acting and per sample of a mini-batch

  std::vector<Pending> pending_;
  // Samples with final returns, waiting for a mini-batch: observations, actions, returns.
  struct Pool {
    std::vector<std::uint8_t> observations, actions;
    std::vector<nn::Scalar> returns;
    std::size_t size() const { return returns.size(); }
  } pool_;
  std::size_t pool_limit() const;
};

}  // namespace svc::agent
