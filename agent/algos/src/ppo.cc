#include "svc/agent/ppo.h"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <stdexcept>

#include "actor_critic_state.h"
#include "spec_sizes.h"
#include "svc/agent/categorical.h"
#include "svc/agent/returns.h"
#include "svc/nn/checkpoint.h"
#include "svc/nn/gradient.h"
#include "svc/nn/ppo_loss.h"
#include "svc/nn/softmax.h"

namespace svc::agent {
namespace {

FeatureSpec sparse_features(AgentOptions& o) {
  FeatureSpec f = feature_spec(o.spec, o.parameters, 1);
  if (f.encoding == Encoding::kGray)
    throw std::invalid_argument("ppo: takes the one-hot or memory input only (onehot=1)");
  return f;
}

// (a - mean) / (sd + 1e-8) over the minibatch, sd with n - 1 as torch's std() (CleanRL, SB3).
void normalize(std::vector<nn::Scalar>& a) {
  if (a.size() < 2) return;
  const double n = static_cast<double>(a.size());
  const double mean = std::accumulate(a.begin(), a.end(), 0.0) / n;
  double ss = 0;
  for (const auto x : a) ss += (x - mean) * (x - mean);
  const double sd = std::sqrt(ss / (n - 1));
  for (auto& x : a) x = static_cast<nn::Scalar>((x - mean) / (sd + 1e-8));
}

}  // namespace

Ppo::Ppo(AgentOptions& o)
    : n_steps_(o.parameters.integer("n_steps", 128)),
      epochs_(o.parameters.integer("epochs", 4)),
      minibatches_(o.parameters.integer("minibatches", 4)),
      gamma_(o.parameters.number("gamma", 0.99)),
      gae_lambda_(o.parameters.number("gae_lambda", 0.95)),
      clip_(o.parameters.number("clip", 0.2)),
      vf_clip_(o.parameters.number("vf_clip", 0.0)),
      vf_coef_(o.parameters.number("vf_coef", 0.5)),
      ent_coef_(o.parameters.number("ent_coef", 0.01)),
      max_grad_norm_(o.parameters.number("max_grad_norm", 0.5)),
      reward_scale_(o.parameters.number("reward_scale", 0.1)),
      target_kl_(o.parameters.number("target_kl", 0.0)),
      lr_(o.parameters.number("lr", 2.5e-4)),
      lr_decay_(o.parameters.integer("lr_decay", 0) != 0),
      normalize_advantage_(o.parameters.integer("normalize_advantage", 1) != 0),

      optimizer_({.learning_rate = lr_, .epsilon = o.parameters.number("adam_eps", 1e-5)}),
      rng_(o.seed),
      features_(sparse_features(o)),
      shaping_(o.parameters.integer("mask_walls", 1) != 0, 0.0) {
  if (n_steps_ < 1) throw std::invalid_argument("ppo: n_steps must be at least 1");
  if (epochs_ < 1) throw std::invalid_argument("ppo: epochs must be at least 1");
  if (minibatches_ < 1) throw std::invalid_argument("ppo: minibatches must be at least 1");
  if (!(clip_ > 0)) throw std::invalid_argument("ppo: clip must be positive");
  if (gae_lambda_ < 0 || gae_lambda_ > 1)
    throw std::invalid_argument("ppo: gae_lambda must be between 0 and 1");
  if (minibatches_ > n_steps_ * o.num_copies)
    throw std::invalid_argument("ppo: more minibatches than samples in a rollout");
  nn::Rng init(o.seed ^ 0x9905EEDULL);
  // A small policy head starts near uniform, as CleanRL's orthogonal init with gain 0.01.
  policy_actions_ = policy_actions(o.spec, o.parameters);
  actor_ = make_learner_net(features_, o.parameters, init, policy_actions_, 0.01);
  critic_ = make_learner_net(features_, o.parameters, init, 1, 1.0);
}

void Ppo::set_training_progress(double fraction) {
  if (lr_decay_) optimizer_.set_learning_rate(lr_ * std::clamp(1.0 - fraction, 0.0, 1.0));
}

void Ppo::act(const Observations& observations, std::span<std::uint8_t> actions) {
  to_sparse_features(observations, features_, acting_, bumper_.sense(observations, features_));
  nn::Matrix logits = actor_.forward(acting_, nn::Mode::kInference);
  shaping_.act(observations, features_, logits);
  const nn::Matrix log_p = nn::log_softmax_columns(logits);
  const nn::Matrix p = log_p.array().exp().matrix();
  acting_log_probs_.resize(static_cast<std::size_t>(observations.count));
  for (int i = 0; i < observations.count; ++i) {
    actions[i] = choose_action(p, i, rng_, deterministic_);
    if (p.rows() < 5 && shaping_.walled(i)) actions[i] = kStopAction;
    // A forced STOP is learned from as move 0 with no advantage (OnPolicyRollout).
    const int learned = actions[i] < p.rows() ? actions[i] : 0;
    acting_log_probs_[static_cast<std::size_t>(i)] = log_p(learned, i);
    bumper_.chose(i, actions[i]);
  }
}

void Ppo::observe(const Transition& t) {
  bumper_.episodes_ended(t);
  if (!training_) return;
  if (rollout_.steps() >= n_steps_) update();  // a driver that never calls learn() still trains
  if (rollout_.steps() == 0) log_probs_.clear();
  shaping_.keep(rollout_.steps() == 0);
  rollout_.add(acting_, t, features_, policy_actions_, reward_scale_,
               rollout_.steps() + 1 == n_steps_);
  log_probs_.insert(log_probs_.end(), acting_log_probs_.begin(), acting_log_probs_.end());
}

void Ppo::learn() {
  if (training_ && rollout_.steps() >= n_steps_) update();
}

void Ppo::update() {
  const int n = rollout_.samples();
  // The critic that the advantages come from is the one before this update: the values of
  // the whole rollout in one pass, and of the observations it bootstraps from.
  const nn::Matrix v = critic_.forward(rollout_.states(), nn::Mode::kInference);
  const std::vector<nn::Scalar> values(v.data(), v.data() + n);
  const std::vector<nn::Scalar> next_values = rollout_.next_values(critic_);
  const Advantages a = estimate_advantages(rollout_.view(values, next_values), gamma_, gae_lambda_);

  order_.resize(static_cast<std::size_t>(n));
  for (int epoch = 0; epoch < epochs_; ++epoch) {
    std::iota(order_.begin(), order_.end(), 0);
    for (int k = n - 1; k > 0; --k)  // Fisher-Yates with the library's seeded draws
      std::swap(order_[static_cast<std::size_t>(k)],
                order_[rng_.below(static_cast<std::uint32_t>(k + 1))]);
    bool stop = false;
    for (int m = 0; m < minibatches_ && !stop; ++m) {
      const std::size_t from = static_cast<std::size_t>(m) * n / minibatches_;
      const std::size_t to = static_cast<std::size_t>(m + 1) * n / minibatches_;
      const double kl = train_minibatch(std::span<const int>(order_).subspan(from, to - from),
                                        a.advantages, a.returns, values);
      stop = target_kl_ > 0 && kl > 1.5 * target_kl_;
    }
    if (stop) break;
  }
  rollout_.clear();
}

double Ppo::train_minibatch(std::span<const int> columns, std::span<const nn::Scalar> advantages,
                            std::span<const nn::Scalar> returns,
                            std::span<const nn::Scalar> values) {
  const std::size_t m = columns.size();
  std::vector<std::uint8_t> actions(m);
  std::vector<nn::Scalar> old_log_probs(m), adv(m), ret(m), old_values(m);
  for (std::size_t j = 0; j < m; ++j) {
    const auto k = static_cast<std::size_t>(columns[j]);
    actions[j] = rollout_.actions()[k];
    old_log_probs[j] = log_probs_[k];
    adv[j] = advantages[k];
    ret[j] = returns[k];
    old_values[j] = values[k];
  }
  if (normalize_advantage_) normalize(adv);
  for (std::size_t j = 0; j < m; ++j)
    if (rollout_.forced()[static_cast<std::size_t>(columns[j])]) adv[j] = 0;

  const nn::SparseBatch batch = rollout_.states().gather(columns);
  actor_.zero_grad();
  critic_.zero_grad();
  nn::Matrix logits = actor_.forward(batch, nn::Mode::kTrain);
  for (std::size_t j = 0; j < m; ++j)
    shaping_.apply(logits, static_cast<Eigen::Index>(j), static_cast<std::size_t>(columns[j]));
  const auto surrogate =
      nn::clipped_surrogate(logits, actions, old_log_probs, adv, clip_, ent_coef_);
  actor_.backward(surrogate.grad, false);
  const auto value_loss =
      nn::clipped_value_loss(critic_.forward(batch, nn::Mode::kTrain), old_values, ret, vf_clip_);
  critic_.backward(value_loss.grad * static_cast<nn::Scalar>(vf_coef_), false);

  const auto params = actor_critic_parameters(actor_, critic_);
  nn::clip_grad_norm(params, max_grad_norm_);
  optimizer_.step(params);
  ++updates_;
  return surrogate.approx_kl;
}

void Ppo::save(nn::CheckpointWriter& w) {
  save_actor_critic(w, actor_, critic_, optimizer_, rng_, updates_);
}

void Ppo::load(const nn::CheckpointReader& r) {
  load_actor_critic(r, actor_, critic_, optimizer_, rng_, updates_);
}

}  // namespace svc::agent
