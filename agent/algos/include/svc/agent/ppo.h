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
// Inputs, actions, rollout and checkpoint are a2c's (OnPolicyActorCritic): the one-hot window
// or the memory observation as a sparse batch (features.h; separate actor and critic of
// make_learner_net), the bumper input, the four moves unless with_stop=1, and STOP forced
// when walled in (learned from with no advantage and no reward).
//
// Parameters (CleanRL's PPO defaults unless noted):
//   n_steps 128        steps per copy in a rollout (with --envs 16: 2048 samples, SB3's)
//   gamma 0.99, gae_lambda 0.95
//   epochs 2, minibatches 4   passes over the rollout, minibatches per pass (Adam steps);
//                      CleanRL's 4 epochs learn as much on the full task's small maps (2 M
//                      steps, 3 seeds) in 1.45x the time (docs/results.md, ppo)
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
//   frames 1, mask_walls 1, compass_prior 0, compass_ties 0, isolation_shaping 0   as a2c
//                      (mask_walls: a move into a wall the window shows beside the robot gets
//                      probability 0; the compass prior is added to the logits; both when
//                      acting and in every minibatch)
#pragma once

#include <vector>

#include "svc/agent/on_policy_actor_critic.h"

namespace svc::agent {

class Ppo : public OnPolicyActorCritic {
 public:
  explicit Ppo(AgentOptions& options);

  // The probability ratio's statistics over the first minibatch of the last update. Before
  // the first minibatch's step the weights are those that acted for every sample of a
  // training's first rollout, so there the ratio is 1 - unless act() and the update shape the
  // logits differently (a wall mask, the STOP action).
  struct RatioStats {
    double approx_kl = 0, clip_fraction = 0;
  };
  const RatioStats& first_minibatch() const { return first_minibatch_; }

 private:
  void update() override;
  nn::Matrix probabilities(const nn::Matrix& logits) override;
  void chose(std::span<const std::uint8_t> actions) override;
  void kept(bool rollout_start) override;
  // One Adam step on the rollout's samples `columns`; returns the ratio's statistics before it.
  RatioStats train_minibatch(std::span<const int> columns, std::span<const nn::Scalar> advantages,
                             std::span<const nn::Scalar> returns,
                             std::span<const nn::Scalar> values);

  int epochs_, minibatches_;
  double clip_, vf_clip_, target_kl_;
  bool normalize_advantage_;
  // The log-probabilities of act()'s last policy, and of the actions it chose under the
  // weights that chose them (the ratio's denominator), per copy and per rollout sample.
  nn::Matrix acting_log_p_;
  std::vector<nn::Scalar> acting_log_probs_, log_probs_;
  std::vector<int> order_;  // the rollout's samples, shuffled for each epoch
  RatioStats first_minibatch_;
};

}  // namespace svc::agent
