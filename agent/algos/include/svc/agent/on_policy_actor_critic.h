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
// planned steps, as RL Zoo's "lin_" schedules and CleanRL's anneal_lr), clip_separately (0;
// 1: the actor's gradient norm and the critic's clipped each on its own, so a spike of the
// value loss - a wall or STOP that costs tens of reward units - does not shrink the policy's
// step), mask_walls (1), compass_prior (0; > 0: the residual policy over the compass) and
// compass_ties (0; action_shaping.h), isolation_shaping (0; > 0: the weight of the lone-dirt
// potential, isolation_shaping.h), hidden1, hidden2, coarse_hidden (the networks, learner_net.h),
// with_stop, frames, bumper, onehot, dirt_presence (the inputs, features.h), update_lag (a2c only;
// below).
//
// update_lag=1: the update of a complete rollout runs on a second thread while the learner
// acts on the next rollout with a copy of the actor's weights from before it (the acting
// actor); the copy takes the new weights when that next rollout is complete and its own update
// starts. So the learner computes while the server steps, at the price of acting with weights
// one update old (a lag as IMPALA's or A3C's, but fixed: the results do not depend on timing).
// A checkpoint waits for the update in flight and keeps the acting actor too, so a resumed run
// goes on exactly as the saved one would have.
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
  void finish_learning() final { join_update(); }
  void set_training_progress(double fraction) final;
  void save(nn::CheckpointWriter& writer) final;
  void load(const nn::CheckpointReader& reader) final;

 protected:
  // `optimizer` steps the actor's parameters, then the critic's (parameters()). The compass
  // prior (compass_prior > 0, compass_ties: action_shaping.h) is read here, for a2c and ppo.
  OnPolicyActorCritic(std::string_view algorithm, AgentOptions& options,
                      const OnPolicyDefaults& defaults, std::unique_ptr<nn::Optimizer> optimizer);

  // One update on the complete rollout, update_rollout() (and update_shaping()'s samples of
  // it); the base then clears it. With update_lag it runs on the update thread: it must
  // touch only the actor, the critic, the optimiser, those two and what side_by_side() and
  // clip_and_step() keep (and a subclass that allows the lag must join it in its
  // destructor: join_update_quietly()).
  virtual void update() = 0;
  const OnPolicyRollout& update_rollout() const { return lagged() ? lagged_rollout_ : rollout_; }
  const ActionShaping& update_shaping() const { return lagged() ? lagged_shaping_ : shaping_; }
  bool lagged() const { return update_lag_ > 0; }
  // For a destructor: waits for an update in flight, ignoring its failure (a learner that is
  // going has no one to report it to).
  void join_update_quietly() noexcept;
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
  // networks' passes of an update, which must not touch the other network. Lagged: one after
  // the other on the update thread (the same bits either way).
  void side_by_side(const std::function<void()>& critic, const std::function<void()>& actor);
  // The step of the optimiser over parameters() with the global norm of their gradients
  // clipped to max_grad_norm (clip_separately: the actor's and the critic's norms each), and
  // one more update counted; the actor's part and the critic's side by side, with the same
  // results as one pass over the list.
  void clip_and_step();
  // net.forward(update_rollout().states(), mode), its leading layers from `layers`' steps
  // (the ones not there yet computed now): the critic's, filled while the server steps; the
  // actor's, kept from act() when reuse_acting_pass_. Bit for bit the pass over the whole
  // rollout. With update_lag, the whole pass now (nothing is computed ahead).
  nn::Matrix rollout_pass(nn::Sequential& net, RolloutLayers& layers, nn::Mode mode);

  int n_steps_, update_lag_, policy_actions_ = 4;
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
  // update_lag: waits for the update in flight, if any, and counts it; rethrows its error.
  void join_update();
  // update_lag: the complete rollout goes to the update thread, once the previous update is
  // joined and its weights copied into the acting actor.
  void start_lagged_update();

  std::string_view algorithm_;
  double lr_, isolation_shaping_;
  bool lr_decay_, clip_separately_;
  std::vector<float> shaped_rewards_;
  std::unique_ptr<nn::Optimizer> optimizer_;
  nn::SparseBatch acting_;  // act()'s input, reused from step to step
  BumperInput bumper_;
  bool gradients_zero_ = false;
  // update_lag: the actor that acts while the update thread trains actor_; the rollout and
  // shaping the update reads while act() and observe() fill rollout_ and shaping_; the
  // learning rate asked for since the last update began (set when the next one begins); the
  // updates the thread finished, counted when it is joined.
  nn::Sequential acting_actor_;
  OnPolicyRollout lagged_rollout_;
  ActionShaping lagged_shaping_;
  double lagged_lr_ = 0.0;
  std::uint64_t lagged_updates_ = 0;
  bool update_in_flight_ = false;
  SideThread side_;
  SideThread update_thread_;  // last: it finishes its job before anything it touches goes
};

}  // namespace svc::agent
