#include "svc/agent/a2c.h"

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
namespace {

nn::Sequential make_net(AgentOptions& o, int inputs, nn::Rng& rng, int outputs, double gain) {
  const int h1 = o.parameters.integer("hidden1", 256);
  const int h2 = o.parameters.integer("hidden2", 64);
  return nn::make_mlp(inputs, {h1, h2}, outputs, rng, gain);
}

}  // namespace

A2c::A2c(AgentOptions& o)
    : n_steps_(o.parameters.integer("n_steps", 5)),
      gamma_(o.parameters.number("gamma", 0.99)),
      vf_coef_(o.parameters.number("vf_coef", 0.5)),
      ent_coef_(o.parameters.number("ent_coef", 0.01)),
      max_grad_norm_(o.parameters.number("max_grad_norm", 0.5)),
      reward_scale_(o.parameters.number("reward_scale", 0.1)),
      optimizer_({.learning_rate = o.parameters.number("lr", 7e-4),
                  .alpha = o.parameters.number("rms_alpha", 0.99),
                  .epsilon = o.parameters.number("rms_eps", 1e-5)}),
      rng_(o.seed),
      features_(feature_spec(o.spec, o.parameters, 1)) {
  nn::Rng init(o.seed ^ 0xA2C0A2C0ULL);
  // A small policy head starts the policy near uniform, as SB3's orthogonal init with gain
  // 0.01 does; the value head starts at the usual scale.
  actor_ = make_net(o, features_.inputs(), init, policy_actions(o.spec, o.parameters), 0.01);
  critic_ = make_net(o, features_.inputs(), init, 1, 1.0);
  if (n_steps_ < 1) throw std::invalid_argument("a2c: n_steps must be at least 1");
}

void A2c::act(const Observations& observations, std::span<std::uint8_t> actions) {
  const nn::Matrix p =
      nn::softmax_columns(actor_.forward(to_features(observations, features_), nn::Mode::kEval));
  for (int i = 0; i < observations.count; ++i) actions[i] = sample_categorical(p, i, rng_);
}

void A2c::observe(const Transition& t) {
  if (!training_) return;
  Step s;
  s.states = to_features(t.observations, features_);
  s.next_states = to_features(t.next_observations, features_);
  s.actions.assign(t.actions.begin(), t.actions.end());
  s.terminated.assign(t.terminated.begin(), t.terminated.end());
  s.truncated.assign(t.truncated.begin(), t.truncated.end());
  s.rewards.assign(t.rewards.begin(), t.rewards.end());
  rollout_.push_back(std::move(s));
  if (static_cast<int>(rollout_.size()) >= n_steps_) update();
}

void A2c::update() {
  const int steps = static_cast<int>(rollout_.size());
  const int copies = static_cast<int>(rollout_.front().actions.size());
  const auto rows = rollout_.front().states.rows();
  const int n = steps * copies;
  // Sample k = t * copies + i: step t, copy i.
  nn::Matrix states(rows, n), next_states(rows, n);
  std::vector<std::uint8_t> actions(n);
  for (int t = 0; t < steps; ++t) {
    states.middleCols(t * copies, copies) = rollout_[t].states;
    next_states.middleCols(t * copies, copies) = rollout_[t].next_states;
    std::copy(rollout_[t].actions.begin(), rollout_[t].actions.end(), actions.begin() + t * copies);
  }
  const nn::Matrix next_values = critic_.forward(next_states, nn::Mode::kEval);

  // n-step returns, backwards: a terminal step stops the sum, a truncated one bootstraps from
  // the critic's value of its own last observation, the rollout's end from the next state.
  std::vector<nn::Scalar> returns(n);
  std::vector<double> running(copies);
  for (int i = 0; i < copies; ++i) running[i] = next_values(0, (steps - 1) * copies + i);
  for (int t = steps - 1; t >= 0; --t) {
    const Step& s = rollout_[t];
    for (int i = 0; i < copies; ++i) {
      const int k = t * copies + i;
      const double r = reward_scale_ * s.rewards[i];
      if (s.terminated[i])
        running[i] = r;
      else if (s.truncated[i])
        running[i] = r + gamma_ * next_values(0, k);
      else
        running[i] = r + gamma_ * running[i];
      returns[k] = static_cast<nn::Scalar>(running[i]);
    }
  }
  rollout_.clear();

  actor_.zero_grad();
  critic_.zero_grad();
  const nn::Matrix values = critic_.forward(states, nn::Mode::kTrain);
  std::vector<nn::Scalar> advantages(n);
  nn::Matrix targets(1, n);
  for (int k = 0; k < n; ++k) {
    advantages[k] = returns[k] - values(0, k);
    targets(0, k) = returns[k];
  }
  const auto pg =
      nn::policy_gradient(actor_.forward(states, nn::Mode::kTrain), actions, advantages, ent_coef_);
  actor_.backward(pg.grad, false);
  auto vf = nn::mse(values, targets);
  critic_.backward(vf.grad * static_cast<nn::Scalar>(vf_coef_), false);

  auto params = actor_.parameters();
  for (auto& p : critic_.parameters()) params.push_back(p);
  nn::clip_grad_norm(params, max_grad_norm_);
  optimizer_.step(params);
  ++updates_;
}

void A2c::save(nn::CheckpointWriter& w) {
  w.add("actor", actor_);
  w.add("critic", critic_);
}

void A2c::load(const nn::CheckpointReader& r) {
  r.load("actor", actor_);
  r.load("critic", critic_);
}

}  // namespace svc::agent
