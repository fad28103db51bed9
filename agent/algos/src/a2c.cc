#include "svc/agent/a2c.h"

#include <algorithm>

#include "spec_sizes.h"
#include "svc/agent/action_mask.h"
#include "svc/agent/categorical.h"
#include "svc/agent/returns.h"
#include "svc/nn/checkpoint.h"
#include "svc/nn/gradient.h"
#include "svc/nn/mlp.h"
#include "svc/nn/mse.h"
#include "svc/nn/policy_gradient.h"
#include "svc/nn/softmax.h"

namespace svc::agent {
namespace {

FeatureSpec sparse_features(AgentOptions& o) {
  FeatureSpec f = feature_spec(o.spec, o.parameters, 1);
  if (f.encoding == Encoding::kGray)
    throw std::invalid_argument("a2c: takes the one-hot or memory input only (onehot=1)");
  return f;
}

}  // namespace

A2c::A2c(AgentOptions& o)
    : n_steps_(o.parameters.integer("n_steps", 5)),
      gamma_(o.parameters.number("gamma", 0.99)),
      gae_lambda_(o.parameters.number("gae_lambda", 1.0)),
      vf_coef_(o.parameters.number("vf_coef", 0.5)),
      ent_coef_(o.parameters.number("ent_coef", 0.01)),
      max_grad_norm_(o.parameters.number("max_grad_norm", 0.5)),
      reward_scale_(o.parameters.number("reward_scale", 0.1)),
      lr_(o.parameters.number("lr", 7e-4)),
      lr_decay_(o.parameters.integer("lr_decay", 0) != 0),
      mask_walls_(o.parameters.integer("mask_walls", 1) != 0),
      optimizer_({.learning_rate = lr_,
                  .alpha = o.parameters.number("rms_alpha", 0.99),
                  .epsilon = o.parameters.number("rms_eps", 1e-5)}),
      rng_(o.seed),
      features_(sparse_features(o)) {
  nn::Rng init(o.seed ^ 0xA2C0A2C0ULL);
  // A small policy head starts the policy near uniform, as SB3's orthogonal init with gain
  // 0.01 does; the value head starts at the usual scale.
  policy_actions_ = policy_actions(o.spec, o.parameters);
  actor_ = make_learner_net(features_, o.parameters, init, policy_actions_, 0.01);
  critic_ = make_learner_net(features_, o.parameters, init, 1, 1.0);
  if (n_steps_ < 1) throw std::invalid_argument("a2c: n_steps must be at least 1");
  if (gae_lambda_ < 0 || gae_lambda_ > 1)
    throw std::invalid_argument("a2c: gae_lambda must be between 0 and 1");
}

void A2c::set_training_progress(double fraction) {
  // lr_decay: linear to 0 over the planned steps, as RL Zoo's "lin_" schedules.
  if (lr_decay_) optimizer_.set_learning_rate(lr_ * std::max(0.0, 1.0 - fraction));
}

void A2c::act(const Observations& observations, std::span<std::uint8_t> actions) {
  const auto copies = static_cast<std::size_t>(observations.count);
  last_action_.resize(copies, -1);
  bumped_.resize(copies);
  const bool memory = features_.encoding == Encoding::kMemory;
  if (features_.bumper) {
    previous_.resize(observations.data.size());
    for (std::size_t i = 0; i < copies; ++i) {
      const auto obs = observations[static_cast<int>(i)];
      const std::span<std::uint8_t> prev(previous_.data() + i * observations.size,
                                         observations.size);
      bumped_[i] = bumped_move(obs, prev, features_, last_action_[i]);
      if (memory) std::copy(obs.begin(), obs.end(), prev.begin());
    }
  }
  to_sparse_features(observations, features_, acting_, bumped_);
  nn::Matrix logits = actor_.forward(acting_, nn::Mode::kInference);
  if (mask_walls_)
    for (int i = 0; i < observations.count; ++i)
      mask_moves(logits, i, blocked_moves(observations[i], features_));
  const nn::Matrix p = nn::softmax_columns(logits);
  for (int i = 0; i < observations.count; ++i) {
    actions[i] = choose_action(p, i, rng_, deterministic_);
    if (p.rows() < 5 && walled_in(observations[i], features_)) actions[i] = kStopAction;
    last_action_[static_cast<std::size_t>(i)] = actions[i];
  }
}

void A2c::observe(const Transition& t) {
  // A new episode starts with no move tried.
  if (last_action_.size() == static_cast<std::size_t>(t.observations.count))
    for (int i = 0; i < t.observations.count; ++i)
      if (t.terminated[i] || t.truncated[i]) last_action_[static_cast<std::size_t>(i)] = -1;
  if (!training_) return;
  if (steps_ >= n_steps_) update();  // a driver that never calls learn() still trains
  const int copies = t.observations.count;
  if (steps_ == 0) {
    copies_ = copies;
    states_.clear(features_.inputs());
    bootstrap_.clear(features_.inputs());
    bootstrap_samples_.clear();
    actions_.clear();
    forced_.clear();
    blocked_.clear();
    terminated_.clear();
    truncated_.clear();
    rewards_.clear();
  } else if (copies != copies_) {
    throw std::invalid_argument("a2c: the number of copies changed within a rollout");
  }
  const bool last = steps_ + 1 == n_steps_;
  for (int i = 0; i < copies; ++i) {
    append_sparse_features(t.observations[i], features_, states_,
                           bumped_.empty() ? -1 : bumped_[static_cast<std::size_t>(i)]);
    if ((t.truncated[i] && !t.terminated[i]) || (last && !t.terminated[i])) {
      append_sparse_features(
          t.next_observations[i], features_, bootstrap_,
          bumped_move(t.next_observations[i], t.observations[i], features_, t.actions[i]));
      bootstrap_samples_.push_back(steps_ * copies + i);
    }
    // A forced STOP (walled_in) is no choice of the policy's: it is learned from as a move
    // without reward whose advantage is zeroed in update().
    const bool forced = t.actions[i] >= policy_actions_;
    rewards_.push_back(forced ? 0.0f : static_cast<float>(reward_scale_ * t.rewards[i]));
    actions_.push_back(forced ? 0 : t.actions[i]);
    forced_.push_back(forced);
    blocked_.push_back(mask_walls_ ? blocked_moves(t.observations[i], features_) : 0);
  }
  terminated_.insert(terminated_.end(), t.terminated.begin(), t.terminated.end());
  truncated_.insert(truncated_.end(), t.truncated.begin(), t.truncated.end());
  ++steps_;
}

void A2c::learn() {
  if (training_ && steps_ >= n_steps_) update();
}

void A2c::update() {
  const int n = steps_ * copies_;
  // The bootstrap values first: a forward pass keeps its input for backward(), so the
  // training pass must be the critic's last before it.
  std::vector<nn::Scalar> next_values(static_cast<std::size_t>(n), 0);
  if (bootstrap_.cols() > 0) {
    const nn::Matrix v = critic_.forward(bootstrap_, nn::Mode::kInference);
    for (int j = 0; j < bootstrap_.cols(); ++j) next_values[bootstrap_samples_[j]] = v(0, j);
  }
  actor_.zero_grad();
  critic_.zero_grad();
  const nn::Matrix values = critic_.forward(states_, nn::Mode::kTrain);
  const Advantages a = estimate_advantages(
      Rollout{steps_, copies_, rewards_, terminated_, truncated_,
              std::span<const nn::Scalar>(values.data(), static_cast<std::size_t>(n)), next_values},
      gamma_, gae_lambda_);

  std::vector<nn::Scalar> advantages = a.advantages;
  for (int k = 0; k < n; ++k)
    if (forced_[static_cast<std::size_t>(k)]) advantages[static_cast<std::size_t>(k)] = 0;
  nn::Matrix logits = actor_.forward(states_, nn::Mode::kTrain);
  for (int k = 0; k < n; ++k) mask_moves(logits, k, blocked_[static_cast<std::size_t>(k)]);
  const auto pg = nn::policy_gradient(logits, actions_, advantages, ent_coef_);
  actor_.backward(pg.grad, false);
  const auto vf = nn::mse(values, Eigen::Map<const nn::Matrix>(a.returns.data(), 1, n));
  critic_.backward(vf.grad * static_cast<nn::Scalar>(vf_coef_), false);

  auto params = actor_.parameters();
  for (auto& p : critic_.parameters()) params.push_back(p);
  nn::clip_grad_norm(params, max_grad_norm_);
  optimizer_.step(params);
  ++updates_;
  steps_ = 0;
}

// The rollout in progress is not kept: a checkpoint is taken or resumed where the episodes in
// flight are cut off anyway.
void A2c::save(nn::CheckpointWriter& w) {
  w.add("actor", actor_);
  w.add("critic", critic_);
  w.add("optimizer", optimizer_);
  w.add("rng", rng_);
  w.set_counter("updates", updates_);
}

void A2c::load(const nn::CheckpointReader& r) {
  // The optimiser steps the actor's parameters, then the critic's (update()).
  auto params = actor_.parameters();
  for (auto& p : critic_.parameters()) params.push_back(p);
  nn::Restore(r)
      .network("actor", actor_)
      .network("critic", critic_)
      .optimizer("optimizer", optimizer_, params)
      .rng("rng", rng_)
      .counter("updates", updates_)
      .apply();
}

}  // namespace svc::agent
