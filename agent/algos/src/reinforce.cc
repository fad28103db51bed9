#include "svc/agent/reinforce.h"

#include <algorithm>
#include <cmath>

#include "learner_inputs.h"
#include "learner_net.h"
#include "svc/agent/categorical.h"
#include "svc/agent/observation_queries.h"
#include "svc/agent/returns.h"
#include "svc/checkpoint/v1/checkpoint.pb.h"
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
    throw std::invalid_argument("reinforce: takes the one-hot or memory input only (onehot=1)");
  if (f.bumper) throw std::invalid_argument("reinforce: has no bumper input (bumper=1)");
  return f;
}

}  // namespace

Reinforce::Reinforce(AgentOptions& o)
    : gamma_(o.parameters.number("gamma", 0.99)),
      ent_coef_(o.parameters.number("ent_coef", 0.02)),
      reward_scale_(o.parameters.number("reward_scale", 0.1)),
      max_grad_norm_(o.parameters.number("max_grad_norm", 1.0)),
      horizon_(o.parameters.integer("horizon", 1000)),
      batch_steps_(o.parameters.integer("batch_steps", 512)),
      normalize_(o.parameters.integer("normalize_advantage", 1) != 0),
      policy_optimizer_({.learning_rate = o.parameters.number("policy_lr", 1e-4)}),
      value_optimizer_({.learning_rate = o.parameters.number("value_lr", 1e-3)}),
      rng_(o.seed),
      features_(sparse_features(o)),
      observation_size_(static_cast<std::size_t>(observation_inputs(o.spec))),
      shaping_(o.parameters.integer("mask_walls", 1) != 0, 0.0),
      pending_(static_cast<std::size_t>(o.num_copies)) {
  if (horizon_ < 1 || batch_steps_ < 1)
    throw std::invalid_argument("reinforce: horizon and batch_steps must be at least 1");
  nn::Rng init(o.seed ^ 0x5E1F0CEULL);
  policy_ =
      make_learner_net(features_, o.parameters, init, policy_actions(o.spec, o.parameters), 0.01);
  value_ = make_learner_net(features_, o.parameters, init, 1, 1.0);
}

void Reinforce::act(const Observations& observations, std::span<std::uint8_t> actions) {
  to_sparse_features(observations, features_, acting_);
  nn::Matrix logits = policy_.forward(acting_, nn::Mode::kInference);
  shaping_.act(observations, features_, logits);
  const nn::Matrix p = nn::softmax_columns(logits);
  for (int i = 0; i < observations.count; ++i) {
    actions[i] = choose_action(p, i, rng_, choice_);
    if (p.rows() < 5 && shaping_.walled(i)) actions[i] = kStopAction;
  }
}

double Reinforce::value(std::span<const std::uint8_t> observation) {
  one_.clear(features_.inputs());
  append_sparse_features(observation, features_, one_);
  return value_.forward(one_, nn::Mode::kInference)(0, 0);
}

void Reinforce::observe(const Transition& t) {
  if (!training_) return;
  if (static_cast<int>(pending_.size()) < t.observations.count)
    pending_.resize(static_cast<std::size_t>(t.observations.count));
  for (int i = 0; i < t.observations.count; ++i) {
    Pending& p = pending_[static_cast<std::size_t>(i)];
    if (t.actions[i] >= policy_.output_size()) {
      // A forced STOP (walled_in) is no choice of the policy's: the episode ends without it.
      finish(p, p.actions.size(), 0.0);
      continue;
    }
    const auto obs = t.observations[i];
    p.observations.insert(p.observations.end(), obs.begin(), obs.end());
    p.actions.push_back(t.actions[i]);
    p.rewards.push_back(static_cast<float>(reward_scale_ * t.rewards[i]));
    if (t.terminated[i]) {
      finish(p, p.actions.size(), 0.0);
    } else if (t.truncated[i]) {
      finish(p, p.actions.size(), value(t.next_observations[i]));
    } else if (p.actions.size() >= 2 * static_cast<std::size_t>(horizon_)) {
      // The older half has `horizon` or more rewards after it: its returns are final.
      finish(p, static_cast<std::size_t>(horizon_), value(t.next_observations[i]));
    }
  }
  // A driver that never calls learn() still trains, in bounded memory.
  while (pool_.size() >= pool_limit()) update();
}

// Room for every copy's largest hand-over at once (2 x horizon steps each) and a batch, so
// learn() - one mini-batch a step, while the server steps - is what drains the pool.
std::size_t Reinforce::pool_limit() const {
  return pending_.size() * 2 * static_cast<std::size_t>(horizon_) +
         static_cast<std::size_t>(batch_steps_);
}

void Reinforce::finish(Pending& p, std::size_t count, double bootstrap) {
  const std::vector<nn::Scalar> g = discounted_returns(p.rewards, gamma_, bootstrap);
  const auto bytes = static_cast<std::ptrdiff_t>(count * observation_size_);
  const auto steps = static_cast<std::ptrdiff_t>(count);
  pool_.observations.insert(pool_.observations.end(), p.observations.begin(),
                            p.observations.begin() + bytes);
  pool_.actions.insert(pool_.actions.end(), p.actions.begin(), p.actions.begin() + steps);
  pool_.returns.insert(pool_.returns.end(), g.begin(), g.begin() + steps);
  p.observations.erase(p.observations.begin(), p.observations.begin() + bytes);
  p.actions.erase(p.actions.begin(), p.actions.begin() + static_cast<std::ptrdiff_t>(count));
  p.rewards.erase(p.rewards.begin(), p.rewards.begin() + static_cast<std::ptrdiff_t>(count));
}

std::span<const nn::Scalar> Reinforce::waiting_returns() const {
  return pool_.returns;
}

std::size_t Reinforce::pending_steps() const {
  std::size_t n = 0;
  for (const auto& p : pending_) n += p.actions.size();
  return n;
}

void Reinforce::learn() {
  if (training_ && pool_.size() >= static_cast<std::size_t>(batch_steps_)) update();
}

void Reinforce::update() {
  const int n = batch_steps_;
  nn::SparseBatch states(features_.inputs());
  std::vector<std::uint8_t> actions(static_cast<std::size_t>(n));
  shaping_.forget();
  nn::Matrix g(1, n);
  for (int k = 0; k < n; ++k) {
    // Take a random sample out of the pool; the last one fills its place.
    const std::size_t last = pool_.size() - 1;
    const std::size_t r = rng_.below(static_cast<std::uint32_t>(pool_.size()));
    std::uint8_t* obs = pool_.observations.data() + r * observation_size_;
    const std::span<const std::uint8_t> observation(obs, observation_size_);
    append_sparse_features(observation, features_, states);
    shaping_.keep(observation, features_);
    actions[static_cast<std::size_t>(k)] = pool_.actions[r];
    g(0, k) = pool_.returns[r];
    std::copy_n(pool_.observations.data() + last * observation_size_, observation_size_, obs);
    pool_.actions[r] = pool_.actions[last];
    pool_.returns[r] = pool_.returns[last];
    pool_.observations.resize(last * observation_size_);
    pool_.actions.pop_back();
    pool_.returns.pop_back();
  }

  if (!gradients_zero_) {
    value_.zero_grad();
    policy_.zero_grad();
  }
  gradients_zero_ = false;
  // The two networks are independent until delta, and again after it: their passes side by
  // side (side_thread.h).
  nn::Matrix v, logits;
  side_.run([&] { v = value_.forward(states, nn::Mode::kTrain); },
            [&] {
              logits = policy_.forward(states, nn::Mode::kTrain);
              for (int k = 0; k < n; ++k) shaping_.apply(logits, k, static_cast<std::size_t>(k));
            });
  std::vector<nn::Scalar> delta(static_cast<std::size_t>(n));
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
  side_.run(
      [&] {
        value_.backward(nn::mse(v, g).grad, false);
        nn::clip_and_step(value_optimizer_, value_.parameters(), max_grad_norm_);
      },
      [&] {
        const auto pg = nn::policy_gradient(logits, actions, delta, ent_coef_);
        policy_.backward(pg.grad, false);
        nn::clip_and_step(policy_optimizer_, policy_.parameters(), max_grad_norm_);
      });
  gradients_zero_ = true;
  ++updates_;
}

// The pool of samples with final returns is kept, so a resumed run learns from them as the
// interrupted one would have; the steps of episodes still in progress are not (a checkpoint
// is taken or resumed where the episodes in flight are cut off anyway).
void Reinforce::save(nn::CheckpointWriter& w) {
  w.add("policy", policy_);
  w.add("value", value_);
  w.add("policy_optimizer", policy_optimizer_);
  w.add("value_optimizer", value_optimizer_);
  w.add("rng", rng_);
  w.set_counter("updates", updates_);
  checkpoint::v1::SamplePool& pool = (*w.message().mutable_sample_pools())["pool"];
  pool.set_observation_size(observation_size_);
  pool.set_observations(reinterpret_cast<const char*>(pool_.observations.data()),
                        pool_.observations.size());
  pool.set_actions(reinterpret_cast<const char*>(pool_.actions.data()), pool_.actions.size());
  pool.mutable_returns()->Assign(pool_.returns.begin(), pool_.returns.end());
}

void Reinforce::load(const nn::CheckpointReader& r) {
  const auto& pools = r.message().sample_pools();
  const auto it = pools.find("pool");
  if (it == pools.end())
    throw nn::CheckpointError(r.path() + ": checkpoint has no sample pool 'pool'");
  const checkpoint::v1::SamplePool& saved = it->second;
  const auto n = static_cast<std::size_t>(saved.returns_size());
  if (saved.observation_size() != observation_size_ || saved.actions().size() != n ||
      saved.observations().size() != n * observation_size_)
    throw nn::CheckpointError(r.path() + ": sample pool of " + std::to_string(n) +
                              " returns does not match its observations and actions");
  nn::Restore(r)
      .network("policy", policy_)
      .network("value", value_)
      .optimizer("policy_optimizer", policy_optimizer_, policy_.parameters())
      .optimizer("value_optimizer", value_optimizer_, value_.parameters())
      .rng("rng", rng_)
      .counter("updates", updates_)
      .then([this, &saved] {
        pool_.observations.assign(saved.observations().begin(), saved.observations().end());
        pool_.actions.assign(saved.actions().begin(), saved.actions().end());
        pool_.returns.assign(saved.returns().begin(), saved.returns().end());
      })
      .apply();
}

}  // namespace svc::agent
