#include "svc/agent/reinforce.h"

#include <algorithm>
#include <cmath>

#include "spec_sizes.h"
#include "svc/agent/categorical.h"
#include "svc/agent/features.h"
#include "svc/nn/checkpoint.h"
#include "svc/nn/gradient.h"
#include "svc/nn/mlp.h"
#include "svc/nn/mse.h"
#include "svc/nn/policy_gradient.h"
#include "svc/nn/softmax.h"

namespace svc::agent {

Reinforce::Reinforce(AgentOptions& o)
    : gamma_(o.parameters.number("gamma", 0.99)),
      ent_coef_(o.parameters.number("ent_coef", 0.01)),
      reward_scale_(o.parameters.number("reward_scale", 0.1)),
      max_grad_norm_(o.parameters.number("max_grad_norm", 1.0)),
      batch_steps_(o.parameters.integer("batch_steps", 512)),
      normalize_(o.parameters.integer("normalize_advantage", 1) != 0),
      policy_optimizer_({.learning_rate = o.parameters.number("policy_lr", 1e-3)}),
      value_optimizer_({.learning_rate = o.parameters.number("value_lr", 1e-3)}),
      rng_(o.seed),
      features_(feature_spec(o.spec, o.parameters, 1)),
      episodes_(o.num_copies),
      observation_size_(static_cast<std::size_t>(observation_inputs(o.spec))) {
  const int h1 = o.parameters.integer("hidden1", 256);
  const int h2 = o.parameters.integer("hidden2", 64);
  nn::Rng init(o.seed ^ 0x5E1F0CEULL);
  policy_ =
      nn::make_mlp(features_.inputs(), {h1, h2}, policy_actions(o.spec, o.parameters), init, 0.01);
  value_ = nn::make_mlp(features_.inputs(), {h1, h2}, 1, init, 1.0);
}

void Reinforce::act(const Observations& observations, std::span<std::uint8_t> actions) {
  const nn::Matrix p =
      nn::softmax_columns(policy_.forward(to_features(observations, features_), nn::Mode::kEval));
  for (int i = 0; i < observations.count; ++i) actions[i] = sample_categorical(p, i, rng_);
}

void Reinforce::observe(const Transition& t) {
  if (!training_) return;
  if (static_cast<int>(episodes_.size()) < t.observations.count)
    episodes_.resize(t.observations.count);
  for (int i = 0; i < t.observations.count; ++i) {
    Episode& e = episodes_[i];
    const auto obs = t.observations[i];
    e.observations.emplace_back(obs.begin(), obs.end());
    e.actions.push_back(t.actions[i]);
    e.rewards.push_back(t.rewards[i]);
    if (t.terminated[i]) {
      finish_episode(i, 0.0);
    } else if (t.truncated[i]) {
      nn::Matrix last(features_.inputs(), 1);
      to_features(t.next_observations[i], features_, last, 0);
      finish_episode(i, value_.forward(last, nn::Mode::kEval)(0, 0));
    }
  }
  if (batch_returns_.size() >= static_cast<std::size_t>(batch_steps_)) update();
}

void Reinforce::finish_episode(int copy, double bootstrap) {
  Episode& e = episodes_[copy];
  const std::size_t n = e.rewards.size();
  std::vector<nn::Scalar> g(n);
  double running = bootstrap;
  for (std::size_t t = n; t-- > 0;) {
    running = reward_scale_ * e.rewards[t] + gamma_ * running;
    g[t] = static_cast<nn::Scalar>(running);
  }
  for (std::size_t t = 0; t < n; ++t) {
    batch_observations_.insert(batch_observations_.end(), e.observations[t].begin(),
                               e.observations[t].end());
    batch_actions_.push_back(e.actions[t]);
    batch_returns_.push_back(g[t]);
  }
  e = Episode{};
}

void Reinforce::update() {
  const auto n = static_cast<int>(batch_returns_.size());
  Observations obs{batch_observations_, n, observation_size_};
  const nn::Matrix states = to_features(obs, features_);

  value_.zero_grad();
  const nn::Matrix v = value_.forward(states, nn::Mode::kTrain);
  const nn::Matrix g = Eigen::Map<const nn::Matrix>(batch_returns_.data(), 1, n);
  std::vector<nn::Scalar> delta(n);
  double mean = 0, sq = 0;
  for (int k = 0; k < n; ++k) {
    delta[k] = g(0, k) - v(0, k);
    mean += delta[k];
    sq += double(delta[k]) * delta[k];
  }
  if (normalize_ && n > 1) {
    // One scale for the whole batch: the step size no longer depends on the reward scale
    // or on how good the baseline already is (the usual variance reduction on top of it).
    mean /= n;
    const double sd = std::sqrt(std::max(sq / n - mean * mean, 0.0)) + 1e-8;
    for (auto& d : delta) d = static_cast<nn::Scalar>((d - mean) / sd);
  }
  value_.backward(nn::mse(v, g).grad, false);
  nn::clip_grad_norm(value_.parameters(), max_grad_norm_);
  value_optimizer_.step(value_.parameters());

  policy_.zero_grad();
  const auto pg = nn::policy_gradient(policy_.forward(states, nn::Mode::kTrain), batch_actions_,
                                      delta, ent_coef_);
  policy_.backward(pg.grad, false);
  nn::clip_grad_norm(policy_.parameters(), max_grad_norm_);
  policy_optimizer_.step(policy_.parameters());
  ++updates_;

  batch_observations_.clear();
  batch_actions_.clear();
  batch_returns_.clear();
}

void Reinforce::save(nn::CheckpointWriter& w) {
  w.add("policy", policy_);
  w.add("value", value_);
}

void Reinforce::load(const nn::CheckpointReader& r) {
  r.load("policy", policy_);
  r.load("value", value_);
}

}  // namespace svc::agent
