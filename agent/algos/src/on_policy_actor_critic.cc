#include "svc/agent/on_policy_actor_critic.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "actor_critic_state.h"
#include "learner_inputs.h"
#include "learner_net.h"
#include "svc/agent/categorical.h"
#include "svc/agent/isolation_shaping.h"
#include "svc/agent/observation_queries.h"
#include "svc/nn/gradient.h"
#include "svc/nn/softmax.h"

namespace svc::agent {
namespace {

FeatureSpec sparse_features(std::string_view algorithm, AgentOptions& o) {
  FeatureSpec f = feature_spec(o.spec, o.parameters, 1);
  if (f.encoding == Encoding::kGray)
    throw std::invalid_argument(std::string(algorithm) +
                                ": takes the one-hot or memory input only (onehot=1)");
  return f;
}

double compass_prior(std::string_view algorithm, AgentOptions& o) {
  const double prior = o.parameters.number("compass_prior", 0.0);
  if (prior < 0)
    throw std::invalid_argument(std::string(algorithm) + ": compass_prior must not be negative");
  return prior;
}

bool compass_first_tie_only(std::string_view algorithm, AgentOptions& o) {
  const auto ties = o.parameters.integer("compass_ties", 0);
  if (ties < 0 || ties > 1)
    throw std::invalid_argument(std::string(algorithm) +
                                ": compass_ties is 0 (favour every equally good compass move) "
                                "or 1 (the first in action order)");
  return ties == 1;
}

}  // namespace

OnPolicyActorCritic::OnPolicyActorCritic(std::string_view algorithm, AgentOptions& o,
                                         const OnPolicyDefaults& d,
                                         std::unique_ptr<nn::Optimizer> optimizer)
    : n_steps_(o.parameters.integer("n_steps", d.n_steps)),
      update_lag_(static_cast<int>(o.parameters.integer("update_lag", 0))),
      gamma_(o.parameters.number("gamma", d.gamma)),
      gae_lambda_(o.parameters.number("gae_lambda", d.gae_lambda)),
      vf_coef_(o.parameters.number("vf_coef", d.vf_coef)),
      ent_coef_(o.parameters.number("ent_coef", d.ent_coef)),
      max_grad_norm_(o.parameters.number("max_grad_norm", d.max_grad_norm)),
      reward_scale_(o.parameters.number("reward_scale", 0.1)),
      rng_(o.seed),
      features_(sparse_features(algorithm, o)),
      shaping_(o.parameters.integer("mask_walls", 1) != 0, compass_prior(algorithm, o),
               compass_first_tie_only(algorithm, o)),
      algorithm_(algorithm),
      lr_(o.parameters.number("lr", d.lr)),
      isolation_shaping_(o.parameters.number("isolation_shaping", 0.0)),
      lr_decay_(o.parameters.integer("lr_decay", 0) != 0),
      clip_separately_(o.parameters.integer("clip_separately", 0) != 0),
      optimizer_(std::move(optimizer)),
      lagged_shaping_(shaping_) {
  const std::string name(algorithm);
  if (n_steps_ < 1) throw std::invalid_argument(name + ": n_steps must be at least 1");
  if (gae_lambda_ < 0 || gae_lambda_ > 1)
    throw std::invalid_argument(name + ": gae_lambda must be between 0 and 1");
  if (update_lag_ < 0 || update_lag_ > 1)
    throw std::invalid_argument(name +
                                ": update_lag is 0 (update, then act) or 1 (act on while "
                                "the last rollout's update runs)");
  if (isolation_shaping_ < 0)
    throw std::invalid_argument(name + ": isolation_shaping must not be negative");
  if (shaping_.prior() > 0 && !features_.compass)
    throw std::invalid_argument(
        name +
        ": compass_prior needs the memory observation's compass (--set observation=memory "
        "--set memory_compass=1)");
  optimizer_->set_learning_rate(lr_);
  nn::Rng init(o.seed ^ d.init_salt);
  // A small policy head starts the policy near uniform, as SB3's and CleanRL's orthogonal
  // init with gain 0.01 does; the value head starts at the usual scale.
  policy_actions_ = policy_actions(o.spec, o.parameters);
  actor_ = make_learner_net(features_, o.parameters, init, policy_actions_, 0.01);
  critic_ = make_learner_net(features_, o.parameters, init, 1, 1.0);
  if (lagged()) {
    acting_actor_ = make_learner_net(features_, o.parameters, init, policy_actions_, 0.01);
    nn::copy_values(acting_actor_.parameters(), actor_.parameters());
    lagged_lr_ = lr_;
  }
}

void OnPolicyActorCritic::join_update_quietly() noexcept {
  try {
    join_update();
  } catch (...) {
  }
}

void OnPolicyActorCritic::set_training_progress(double fraction) {
  if (!lr_decay_) return;
  const double lr = lr_ * std::clamp(1.0 - fraction, 0.0, 1.0);
  // The optimiser may be stepping on the update thread: the next update begins with it.
  if (lagged())
    lagged_lr_ = lr;
  else
    optimizer_->set_learning_rate(lr);
}

nn::Matrix OnPolicyActorCritic::probabilities(const nn::Matrix& logits) {
  return nn::softmax_columns(logits);
}

void OnPolicyActorCritic::act(const Observations& observations, std::span<std::uint8_t> actions) {
  to_sparse_features(observations, features_, acting_, bumper_.sense(observations, features_));
  if (!training_) join_update();  // evaluated: with all it learned
  nn::Sequential& actor = lagged() && training_ ? acting_actor_ : actor_;
  nn::Matrix logits;
  // The step this is, unless the rollout is complete (then it is the next one's first, acted
  // on with the weights before the update and computed again after it).
  const int step = rollout_.steps();
  const int depth = training_ && reuse_acting_pass_ && !lagged() && step < n_steps_
                        ? actor.layers_by_columns(acting_.cols())
                        : 0;
  if (depth > 0) {
    const std::vector<nn::Matrix> leading =
        actor.forward_leading(acting_, 0, acting_.cols(), depth);
    actor_layers_.set(step, n_steps_, acting_.cols(), leading);
    logits = actor.forward_rest(acting_, leading, nn::Mode::kInference);
  } else {
    logits = actor.forward(acting_, nn::Mode::kInference);
  }
  shaping_.act(observations, features_, logits);
  const nn::Matrix p = probabilities(logits);
  for (int i = 0; i < observations.count; ++i) {
    actions[i] = choose_action(p, i, rng_, choice_);
    if (p.rows() < 5 && shaping_.walled(i)) actions[i] = kStopAction;
    bumper_.chose(i, actions[i]);
  }
  chose(actions.first(static_cast<std::size_t>(observations.count)));
}

void OnPolicyActorCritic::observe(const Transition& t) {
  bumper_.episodes_ended(t);
  if (!training_) return;
  learn();  // a driver that never calls learn() still trains
  const bool start = rollout_.steps() == 0;
  shaping_.keep(start);
  kept(start);
  // acting_ holds act()'s inputs for t.observations: the trainer observes a step before it
  // acts on the next one.
  rollout_.add(acting_, isolation_shaping_ > 0 ? shaped(t) : t, features_, policy_actions_,
               reward_scale_, rollout_.steps() + 1 == n_steps_);
}

Transition OnPolicyActorCritic::shaped(const Transition& t) {
  shaped_rewards_.assign(t.rewards.begin(), t.rewards.end());
  for (int i = 0; i < t.observations.count; ++i)
    shaped_rewards_[static_cast<std::size_t>(i)] -= static_cast<float>(
        isolation_shaping_ * lone_dirt_change(t.observations[i], features_, t.actions[i]));
  Transition out = t;
  out.rewards = shaped_rewards_;
  return out;
}

void OnPolicyActorCritic::learn() {
  if (!training_) return;
  if (rollout_.steps() < n_steps_) {
    // While the server steps: the critic's pass on the steps observed so far. (On the side
    // thread it lengthened the round trip more than it saved: that core is the server's
    // while it steps.) Not with update_lag: the update thread is changing the critic.
    if (lagged()) return;
    if (const int depth = critic_.layers_by_columns(rollout_.copies()); depth > 0)
      critic_layers_.fill(critic_, rollout_.states(), rollout_.steps(), n_steps_, rollout_.copies(),
                          depth);
    return;
  }
  if (lagged()) {
    start_lagged_update();
    return;
  }
  update();
  rollout_.clear();
  actor_layers_.clear();
  critic_layers_.clear();
}

nn::Matrix OnPolicyActorCritic::rollout_pass(nn::Sequential& net, RolloutLayers& layers,
                                             nn::Mode mode) {
  const OnPolicyRollout& rollout = update_rollout();
  const int depth = lagged() ? 0 : net.layers_by_columns(rollout.copies());
  if (depth == 0) return net.forward(rollout.states(), mode);
  layers.fill(net, rollout.states(), rollout.steps(), n_steps_, rollout.copies(), depth);
  return net.forward_rest(rollout.states(), layers.outputs(), mode);
}

void OnPolicyActorCritic::join_update() {
  if (!update_in_flight_) return;
  update_in_flight_ = false;
  update_thread_.wait();
  updates_ += lagged_updates_;
  lagged_updates_ = 0;
}

void OnPolicyActorCritic::start_lagged_update() {
  join_update();
  nn::copy_values(acting_actor_.parameters(), actor_.parameters());
  std::swap(rollout_, lagged_rollout_);
  rollout_.clear();
  shaping_.swap_samples(lagged_shaping_);
  if (lr_decay_) optimizer_->set_learning_rate(lagged_lr_);
  update_thread_.start([this] { update(); });
  update_in_flight_ = true;
}

std::vector<nn::Parameter> OnPolicyActorCritic::parameters() {
  return actor_critic_parameters(actor_, critic_);
}

void OnPolicyActorCritic::clear_gradients() {
  if (!gradients_zero_) {
    actor_.zero_grad();
    critic_.zero_grad();
  }
  gradients_zero_ = false;
}

void OnPolicyActorCritic::side_by_side(const std::function<void()>& critic,
                                       const std::function<void()>& actor) {
  // A lagged update has the update thread to itself: the two cores are the acting thread's
  // and the server's as much as its own, and a third busy thread cost 10-15 % (measured).
  if (lagged()) {
    critic();
    actor();
    return;
  }
  side_.run(critic, actor);
}

void OnPolicyActorCritic::clip_and_step() {
  const auto params = parameters();
  const std::size_t split = actor_.parameters().size();
  // clip_grad_norm()'s sum: each part's squares, added in the list's order.
  std::vector<double> squares(params.size());
  auto square = [&](std::size_t first, std::size_t last) {
    for (std::size_t i = first; i < last; ++i)
      squares[i] = static_cast<double>(params[i].grad->squaredNorm());
  };
  side_by_side([&] { square(split, params.size()); }, [&] { square(0, split); });
  auto norm = [&](std::size_t first, std::size_t last) {
    double sq = 0.0;
    for (std::size_t i = first; i < last; ++i) sq += squares[i];
    return std::sqrt(sq);
  };
  nn::Scalar actor_scale, critic_scale;
  if (clip_separately_) {
    actor_scale = nn::clip_scale(norm(0, split), max_grad_norm_);
    critic_scale = nn::clip_scale(norm(split, params.size()), max_grad_norm_);
  } else {
    actor_scale = critic_scale = nn::clip_scale(norm(0, params.size()), max_grad_norm_);
  }
  optimizer_->begin_step(params);
  side_by_side([&] { optimizer_->step_part(params, split, params.size(), critic_scale); },
               [&] { optimizer_->step_part(params, 0, split, actor_scale); });
  gradients_zero_ = true;
  ++(lagged() ? lagged_updates_ : updates_);  // updates_ is the caller's to read
}

void OnPolicyActorCritic::save(nn::CheckpointWriter& w) {
  join_update();
  save_actor_critic(w, actor_, critic_, *optimizer_, rng_, updates_,
                    lagged() ? &acting_actor_ : nullptr);
}

void OnPolicyActorCritic::load(const nn::CheckpointReader& r) {
  join_update();
  load_actor_critic(r, actor_, critic_, *optimizer_, rng_, updates_,
                    lagged() ? &acting_actor_ : nullptr);
  actor_layers_.clear();
  critic_layers_.clear();
}

}  // namespace svc::agent
