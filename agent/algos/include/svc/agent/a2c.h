// Synchronous advantage actor-critic (Mnih et al. 2016, "A2C"), the way Stable-Baselines3
// does it: every copy of the vector environment steps n_steps times, then one update on the
// n_steps x copies samples with n-step returns (bootstrapped from the critic at the end of
// the rollout, and also where an episode was truncated: a time limit is not a terminal
// state), an entropy bonus, a value loss, RMSprop and global gradient-norm clipping.
// gae_lambda below 1 replaces the n-step returns by generalised advantage estimation.
// Acting, inputs, rollout and checkpoint: OnPolicyActorCritic.
//
// Speed: the input is the one-hot cell kinds as a sparse batch (features.h), so the first
// layer adds ~120 weight columns per sample instead of multiplying 605; the update runs in
// learn(), while the server steps the copies (agent.h).
//
// Parameters (SB3's defaults unless noted): n_steps 5, gamma 0.99, gae_lambda 1, lr 7e-4,
// vf_coef 0.5, ent_coef 0.01 (SB3 0.0; Mnih et al. 0.01), max_grad_norm 0.5, rms_alpha 0.99,
// rms_eps 1e-5, hidden1 256, hidden2 64 (separate actor and critic MLPs, ReLU), reward_scale
// 0.1 (rewards are multiplied by it for learning only: a wall costs -1 per dirt cell left,
// tens of reward units, and would swamp the clipped gradient), with_stop 0 (the four moves, as
// the random walk), frames 1 (input: features.h; a2c always takes the one-hot encoding),
// mask_walls 1 (invalid-action masking: a move into a wall the window shows beside the robot
// gets probability 0, in acting and in the update alike; 0 lets the policy learn to avoid
// walls from their penalty alone), compass_prior 0 (> 0, with the memory observation's
// compass: this is added to the logits of what following the compass would do, in acting
// and in the update alike - residual policy learning over the compass agent, which the
// policy starts close to and learns to depart from; action_mask.h), compass_ties 0 (which
// equally good compass moves the prior favours: 0 all of them, as the compass agent's
// tie_break 0 chooses among them at random; 1 the first in action order, as its tie_break 1),
// lr_decay 0, update_lag 0 (1: the update runs on a second thread while the learner acts on,
// with weights one update old; OnPolicyActorCritic).
#pragma once

#include "svc/agent/on_policy_actor_critic.h"

namespace svc::agent {

class A2c final : public OnPolicyActorCritic {
 public:
  explicit A2c(AgentOptions& options);
  // An update in flight (update_lag) is this class's update(): it ends before the class does.
  ~A2c() override { join_update_quietly(); }

 private:
  void update() override;
};

}  // namespace svc::agent
