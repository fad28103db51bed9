// Proximal policy optimisation (Schulman et al. 2017), clipped objective, the way CleanRL
// and Stable-Baselines3 do it for vector inputs: every copy of the vector environment steps
// n_steps times; generalised advantage estimation over the rollout (bootstrapped from the
// critic at the rollout's end and where an episode was truncated, not at a termination);
// then `epochs` passes over the rollout in shuffled minibatches, each one Adam step on the
// clipped surrogate (ppo_loss.h), the value loss times vf_coef, an entropy bonus, advantages
// normalised per minibatch and the global gradient norm clipped.
//
// The ratio's denominator is the behaviour policy's probability of the action, kept from
// act(): the training loop runs learn() - the update - between act() and the next observe(),
// so the first step of a rollout is chosen by the weights before the previous rollout's
// update, and only act() knows which weights those were (agent.h).
//
// Inputs and actions are a2c's (a2c.h): the one-hot window or the memory observation as a
// sparse batch (features.h; separate actor and critic of make_learner_net), the bumper
// input, the four moves unless with_stop=1, and STOP forced when walled in (learned from
// with no advantage and no reward).
//
// Parameters (CleanRL's PPO defaults unless noted):
//   n_steps 128        steps per copy in a rollout (with --envs 16: 2048 samples, SB3's)
//   gamma 0.99, gae_lambda 0.95
//   epochs 4, minibatches 4   passes over the rollout, minibatches per pass (Adam steps)
//   clip 0.2           the surrogate's ratio range [1 - clip, 1 + clip]
//   vf_clip 0          > 0: the clipped value loss with this range (CleanRL's clip_vloss
//                      uses clip; 0 is SB3's default, no clipping: with reward_scale 0.1 a
//                      wall can still move a return by several units, which a range of 0.2
//                      would take many updates to follow)
//   lr 2.5e-4, adam_eps 1e-5, lr_decay 0 (1: linear to 0 over the training's planned steps,
//                      CleanRL's anneal_lr)
//   ent_coef 0.01, vf_coef 0.5, max_grad_norm 0.5
//   normalize_advantage 1, target_kl 0 (> 0: stop a rollout's epochs once a minibatch's
//                      approximate KL exceeds 1.5 target_kl, as SB3; 0: never)
//   reward_scale 0.1   rewards are multiplied by it for learning only (a2c.h: a wall or STOP
//                      costs -1 per dirt cell left)
//   hidden1 256, hidden2 64 (coarse_hidden 64 for the memory input), with_stop 0, bumper 0,
//   frames 1, mask_walls 1   as a2c (mask_walls: a move into a wall the window shows beside
//                      the robot gets probability 0, when acting and in every minibatch)
#pragma once

#include <vector>

#include "svc/agent/action_shaping.h"
#include "svc/agent/agent.h"
#include "svc/agent/bumper_input.h"
#include "svc/agent/features.h"
#include "svc/agent/on_policy_rollout.h"
#include "svc/agent/registry.h"
#include "svc/nn/adam.h"
#include "svc/nn/rng.h"
#include "svc/nn/sequential.h"
#include "svc/nn/sparse.h"

namespace svc::agent {

class Ppo : public Agent {
 public:
  explicit Ppo(AgentOptions& options);
  std::string_view algorithm() const override { return "ppo"; }
  void act(const Observations& observations, std::span<std::uint8_t> actions) override;
  void observe(const Transition& transition) override;
  void learn() override;
  bool learns() const override { return true; }
  void set_training(bool training) override { training_ = training; }
  void set_deterministic(bool deterministic) override { deterministic_ = deterministic; }
  void set_training_progress(double fraction) override;
  std::uint64_t updates() const override { return updates_; }
  void save(nn::CheckpointWriter& writer) override;
  void load(const nn::CheckpointReader& reader) override;

 private:
  void update();
  // One Adam step on the rollout's samples `columns`; returns the minibatch's approximate KL.
  double train_minibatch(std::span<const int> columns, std::span<const nn::Scalar> advantages,
                         std::span<const nn::Scalar> returns, std::span<const nn::Scalar> values);

  int n_steps_, epochs_, minibatches_, policy_actions_ = 4;
  double gamma_, gae_lambda_, clip_, vf_clip_, vf_coef_, ent_coef_, max_grad_norm_;
  double reward_scale_, target_kl_, lr_;
  bool lr_decay_, normalize_advantage_;
  nn::Sequential actor_, critic_;
  nn::Adam optimizer_;
  nn::Rng rng_;
  FeatureSpec features_;
  bool training_ = true, deterministic_ = false;
  std::uint64_t updates_ = 0;

  // What act() decided, which observe() moves into the rollout: the input of every copy and
  // the log-probability of its action under the weights that chose it.
  nn::SparseBatch acting_;
  std::vector<nn::Scalar> acting_log_probs_;
  BumperInput bumper_;
  OnPolicyRollout rollout_;
  std::vector<nn::Scalar> log_probs_;  // the behaviour policy's, per sample of the rollout
  ActionShaping shaping_;              // mask_walls, per copy and per sample
  std::vector<int> order_;             // the rollout's samples, shuffled for each epoch
};

}  // namespace svc::agent
