#include "svc/agent/a2c.h"

#include <algorithm>

#include "actor_critic_state.h"
#include "spec_sizes.h"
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
      compass_prior_(o.parameters.number("compass_prior", 0.0)),
      lr_decay_(o.parameters.integer("lr_decay", 0) != 0),

      optimizer_({.learning_rate = lr_,
                  .alpha = o.parameters.number("rms_alpha", 0.99),
                  .epsilon = o.parameters.number("rms_eps", 1e-5)}),
      rng_(o.seed),
      features_(sparse_features(o)),
      shaping_(o.parameters.integer("mask_walls", 1) != 0, compass_prior_) {
  nn::Rng init(o.seed ^ 0xA2C0A2C0ULL);
  // A small policy head starts the policy near uniform, as SB3's orthogonal init with gain
  // 0.01 does; the value head starts at the usual scale.
  policy_actions_ = policy_actions(o.spec, o.parameters);
  actor_ = make_learner_net(features_, o.parameters, init, policy_actions_, 0.01);
  critic_ = make_learner_net(features_, o.parameters, init, 1, 1.0);
  if (n_steps_ < 1) throw std::invalid_argument("a2c: n_steps must be at least 1");
  if (gae_lambda_ < 0 || gae_lambda_ > 1)
    throw std::invalid_argument("a2c: gae_lambda must be between 0 and 1");
  if (compass_prior_ < 0) throw std::invalid_argument("a2c: compass_prior must not be negative");
  if (compass_prior_ > 0 && !features_.compass)
    throw std::invalid_argument(
        "a2c: compass_prior needs the memory observation's compass (--set observation=memory "
        "--set memory_compass=1)");
}

void A2c::set_training_progress(double fraction) {
  // lr_decay: linear to 0 over the planned steps, as RL Zoo's "lin_" schedules.
  if (lr_decay_) optimizer_.set_learning_rate(lr_ * std::max(0.0, 1.0 - fraction));
}

void A2c::act(const Observations& observations, std::span<std::uint8_t> actions) {
  to_sparse_features(observations, features_, acting_, bumper_.sense(observations, features_));
  nn::Matrix logits = actor_.forward(acting_, nn::Mode::kInference);
  shaping_.act(observations, features_, logits);
  const nn::Matrix p = nn::softmax_columns(logits);
  for (int i = 0; i < observations.count; ++i) {
    actions[i] = choose_action(p, i, rng_, deterministic_);
    if (p.rows() < 5 && shaping_.walled(i)) actions[i] = kStopAction;
    bumper_.chose(i, actions[i]);
  }
}

void A2c::observe(const Transition& t) {
  bumper_.episodes_ended(t);
  if (!training_) return;
  if (rollout_.steps() >= n_steps_) update();  // a driver that never calls learn() still trains
  shaping_.keep(rollout_.steps() == 0);
  // acting_ holds act()'s inputs for t.observations: the trainer observes a step before it
  // acts on the next one.
  rollout_.add(acting_, t, features_, policy_actions_, reward_scale_,
               rollout_.steps() + 1 == n_steps_);
}

void A2c::learn() {
  if (training_ && rollout_.steps() >= n_steps_) update();
}

void A2c::update() {
  const int n = rollout_.samples();
  // The bootstrap values first: a forward pass keeps its input for backward(), so the
  // training pass must be the critic's last before it.
  const std::vector<nn::Scalar> next_values = rollout_.next_values(critic_);
  actor_.zero_grad();
  critic_.zero_grad();
  const nn::Matrix values = critic_.forward(rollout_.states(), nn::Mode::kTrain);
  const Advantages a = estimate_advantages(
      rollout_.view(std::span<const nn::Scalar>(values.data(), static_cast<std::size_t>(n)),
                    next_values),
      gamma_, gae_lambda_);

  // A forced STOP (walled_in) is no choice of the policy's: no advantage (OnPolicyRollout).
  std::vector<nn::Scalar> advantages = a.advantages;
  for (int k = 0; k < n; ++k)
    if (rollout_.forced()[static_cast<std::size_t>(k)]) advantages[static_cast<std::size_t>(k)] = 0;
  nn::Matrix logits = actor_.forward(rollout_.states(), nn::Mode::kTrain);
  for (int k = 0; k < n; ++k) shaping_.apply(logits, k, static_cast<std::size_t>(k));
  const auto pg = nn::policy_gradient(logits, rollout_.actions(), advantages, ent_coef_);
  actor_.backward(pg.grad, false);
  const auto vf = nn::mse(values, Eigen::Map<const nn::Matrix>(a.returns.data(), 1, n));
  critic_.backward(vf.grad * static_cast<nn::Scalar>(vf_coef_), false);

  const auto params = actor_critic_parameters(actor_, critic_);
  nn::clip_grad_norm(params, max_grad_norm_);
  optimizer_.step(params);
  ++updates_;
  rollout_.clear();
}

void A2c::save(nn::CheckpointWriter& w) {
  save_actor_critic(w, actor_, critic_, optimizer_, rng_, updates_);
}

void A2c::load(const nn::CheckpointReader& r) {
  load_actor_critic(r, actor_, critic_, optimizer_, rng_, updates_);
}

}  // namespace svc::agent
