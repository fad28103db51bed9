// What a2c and ppo are alike in: an on-policy actor-critic that acts on every copy of a vector
// environment, keeps the steps since its last update (OnPolicyRollout) and updates once a
// rollout of n_steps per copy is complete. This base owns the actor and the critic, their
// inputs (features.h, the bumper), the action shaping (the wall mask, a compass prior, the
// STOP forced when walled in), the rollout, the sampling generator, the optimiser, the
// learning-rate schedule, the update count and the checkpoint; an algorithm supplies its
// parameters and its update().
//
// Parameters read here (each algorithm gives its own defaults): n_steps, gamma, gae_lambda,
// vf_coef, ent_coef, max_grad_norm, reward_scale, lr, lr_decay (1: linear to 0 over the
// planned steps, as RL Zoo's "lin_" schedules and CleanRL's anneal_lr), mask_walls (1),
// isolation_shaping (0; > 0: the weight of the lone-dirt potential, isolation_shaping.h),
// hidden1, hidden2, coarse_hidden (the networks, spec_sizes.h), with_stop, frames, bumper,
// onehot, dirt_presence (the inputs, features.h).
#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <span>
#include <string_view>
#include <vector>

#include "svc/agent/action_shaping.h"
#include "svc/agent/agent.h"
#include "svc/agent/bumper_input.h"
#include "svc/agent/features.h"
#include "svc/agent/learner.h"
#include "svc/agent/on_policy_rollout.h"
#include "svc/agent/registry.h"
#include "svc/agent/rollout_layers.h"
#include "svc/agent/side_thread.h"
#include "svc/nn/optimizer.h"
#include "svc/nn/rng.h"
#include "svc/nn/sequential.h"
#include "svc/nn/sparse.h"

namespace svc::agent {

// An algorithm's defaults for the parameters the base reads.
struct OnPolicyDefaults {
  int n_steps;
  double gamma, gae_lambda, lr, vf_coef, ent_coef, max_grad_norm;
  // Mixed into the seed of the networks' initial weights, one per algorithm.
  std::uint64_t init_salt;
};

class OnPolicyActorCritic : public Learner {
 public:
  std::string_view algorithm() const final { return algorithm_; }
  void act(const Observations& observations, std::span<std::uint8_t> actions) final;
  void observe(const Transition& transition) final;
  void learn() final;
  void set_training_progress(double fraction) final;
  void save(nn::CheckpointWriter& writer) final;
  void load(const nn::CheckpointReader& reader) final;

 protected:
  // `optimizer` steps the actor's parameters, then the critic's (parameters()); `prior` > 0
  // is a compass prior (action_mask.h).
  OnPolicyActorCritic(std::string_view algorithm, AgentOptions& options,
                      const OnPolicyDefaults& defaults, std::unique_ptr<nn::Optimizer> optimizer,
                      double prior = 0.0);

  // One update on the complete rollout; the base then clears it and counts the update
  // unless update() counted its own (ppo: one per minibatch).
  virtual void update() = 0;
  // The policy's probabilities of act()'s shaped logits (a2c: their softmax).
  virtual nn::Matrix probabilities(const nn::Matrix& logits);
  // act() chose `actions` from probabilities(): what an algorithm keeps of it (ppo: the
  // log-probabilities of the actions), before observe() adds the step to the rollout.
  virtual void chose(std::span<const std::uint8_t> /*actions*/) {}
  // observe() added act()'s step to the rollout; `rollout_start`: it is the rollout's first.
  virtual void kept(bool /*rollout_start*/) {}

  std::vector<nn::Parameter> parameters();  // the optimiser's list: actor's, then critic's
  // Before an update's backward passes: zeroes the gradients unless clip_and_step() left
  // them so (it does, in the same pass as the step).
  void clear_gradients();
  // Runs `critic` on the side thread and `actor` on this one (side_thread.h): the two
  // networks' passes of an update, which must not touch the other network.
  void side_by_side(const std::function<void()>& critic, const std::function<void()>& actor);
  // The step of the optimiser over parameters() with the global norm of their gradients
  // clipped to max_grad_norm, and one more update counted; the actor's part and the
  // critic's side by side, with the same results as one pass over the list.
  void clip_and_step();
  // net.forward(rollout_.states(), mode), its leading layers from `layers`' steps (the ones
  // not there yet computed now): the critic's, filled while the server steps; the actor's,
  // kept from act() when reuse_acting_pass_. Bit for bit the pass over the whole rollout.
  nn::Matrix rollout_pass(nn::Sequential& net, RolloutLayers& layers, nn::Mode mode);

  int n_steps_, policy_actions_ = 4;
  double gamma_, gae_lambda_, vf_coef_, ent_coef_, max_grad_norm_, reward_scale_;
  nn::Sequential actor_, critic_;
  nn::Rng rng_;
  FeatureSpec features_;
  OnPolicyRollout rollout_;
  ActionShaping shaping_;
  RolloutLayers actor_layers_, critic_layers_;
  // act()'s actor pass is the update's on the same inputs (a2c: one update a rollout, with
  // the weights that acted on all its steps but the first); ppo's minibatches are not.
  bool reuse_acting_pass_ = false;

 private:
  // The transition with its rewards shaped by the lone-dirt potential (isolation_shaping).
  Transition shaped(const Transition& t);

  std::string_view algorithm_;
  double lr_, isolation_shaping_;
  bool lr_decay_;
  std::vector<float> shaped_rewards_;
  std::unique_ptr<nn::Optimizer> optimizer_;
  nn::SparseBatch acting_;  // act()'s input, reused from step to step
  BumperInput bumper_;
  bool gradients_zero_ = false;
  SideThread side_;
};

}  // namespace svc::agent
