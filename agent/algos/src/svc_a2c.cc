#include "svc/agent/svc_a2c.h"

#include <algorithm>
#include <cmath>

#include "learner_inputs.h"
#include "learner_net.h"
#include "svc/agent/categorical.h"
#include "svc/agent/features.h"
#include "svc/agent/observation_queries.h"
#include "svc/checkpoint/v1/checkpoint.pb.h"
#include "svc/nn/checkpoint.h"
#include "svc/nn/gradient.h"
#include "svc/nn/mse.h"

namespace svc::agent {
namespace {

SvcA2cArchitecture architecture(AgentOptions& o, const FeatureSpec& features) {
  SvcA2cArchitecture a;
  a.inputs = features.inputs();
  a.actions = policy_actions(o.spec, o.parameters);
  a.dropout = o.parameters.number("dropout", 0.4);
  a.hidden1 = o.parameters.integer_in("hidden1", 512, 1, kMaxLayerWidth);
  a.hidden2 = o.parameters.integer_in("hidden2", 32, 1, kMaxLayerWidth);
  return a;
}

// replay_sampled: 1 keeps the executed action, 0 the probabilities (the paper's memory).
SvcA2c::ReplayAction replay_action(AgentOptions& o) {
  const int v = o.parameters.integer("replay_sampled", 1);
  if (v == 1) return SvcA2c::ReplayAction::kSampled;
  if (v == 0) return SvcA2c::ReplayAction::kProbabilities;
  throw std::invalid_argument("svc-a2c: replay_sampled must be 0 or 1");
}

FeatureSpec input_features(AgentOptions& o) {
  return feature_spec(o.spec, o.parameters, 1);
}

// The replay memory's size: it must hold what the first update waits for (warmup and a
// batch), or learning never starts.
std::size_t replay_capacity(AgentOptions& o, int first_update) {
  const int memory = o.parameters.integer_in("memory", 50000, 1, 100'000'000);
  if (memory < first_update)
    throw std::invalid_argument("svc-a2c: memory " + std::to_string(memory) +
                                " is smaller than the " + std::to_string(first_update) +
                                " samples the first update waits for (warmup and batch): it "
                                "would never learn");
  return static_cast<std::size_t>(memory);
}

}  // namespace

SvcA2c::SvcA2c(AgentOptions& o)
    : arch_(architecture(o, input_features(o))),
      gamma_(o.parameters.number("gamma", 0.95)),
      tau_(o.parameters.number("tau", 0.01)),
      ent_coef_(o.parameters.number("ent_coef", 0.03)),
      reward_scale_(o.parameters.number("reward_scale", 0.1)),
      batch_size_(o.parameters.integer("batch", 128)),
      warmup_(o.parameters.integer("warmup", 2000)),
      replay_ratio_(o.parameters.number("replay_ratio", 1.0)),
      replay_action_(replay_action(o)),
      vertices_(o.parameters.integer("critic_vertices", 1) != 0),
      explore_eps_(o.parameters.number("explore_eps", 0.1)),
      input_centre_(o.parameters.number("input_centre", 0.5)),
      rng_(o.seed),
      features_(input_features(o)),
      // The one-hot and memory encodings are mostly zeros: without dropout, whose layer
      // comes first and needs a dense input, the first layer adds one weight column per entry.
      sparse_(features_.encoding != Encoding::kGray && arch_.dropout == 0),
      actor_(make_svc_a2c_actor(arch_, rng_, o.seed + 1)),
      target_actor_(make_svc_a2c_actor(arch_, rng_, o.seed + 11)),
      critic_(arch_, rng_, o.seed + 21),
      target_critic_(arch_, rng_, o.seed + 31),
      actor_optimizer_({.learning_rate = o.parameters.number("actor_lr", 1e-4)}),
      critic_optimizer_({.learning_rate = o.parameters.number("critic_lr", 1e-3)}),
      memory_(replay_capacity(o, std::max(warmup_, batch_size_)),
              static_cast<std::size_t>(observation_inputs(o.spec)), arch_.actions) {
  // The targets start as copies of the models they follow.
  nn::copy_values(target_actor_.parameters(), actor_.parameters());
  nn::copy_values(target_critic_.parameters(), critic_.parameters());
  if (batch_size_ < 1 || !(replay_ratio_ > 0))
    throw std::invalid_argument("svc-a2c: batch must be at least 1 and replay_ratio positive");
}

template <class Observation>
void SvcA2c::encode(int count, Observation observation, Input& input) const {
  input.sparse = sparse_;
  if (sparse_) {
    input.batch.clear(features_.inputs());
    for (int j = 0; j < count; ++j) append_sparse_features(observation(j), features_, input.batch);
    return;
  }
  input.dense.resize(features_.inputs(), count);
  for (int j = 0; j < count; ++j) to_features(observation(j), features_, input.dense, j);
  if (features_.encoding == Encoding::kGray && input_centre_ != 0)
    input.dense.array() -= static_cast<nn::Scalar>(input_centre_);
}

void SvcA2c::act(const Observations& observations, std::span<std::uint8_t> actions) {
  // Acting is prediction, as Keras' predict(): no dropout.
  encode(
      observations.count, [&](int j) { return observations[j]; }, acting_);
  last_probabilities_ =
      with(acting_, [&](const auto& x) { return actor_.forward(x, nn::Mode::kInference); });
  for (int i = 0; i < observations.count; ++i) {
    // Exploration: a uniform move (never STOP, which ends the episode), with probability
    // explore_eps during training and always while the memory warms up.
    if (training_ && (memory_.size() < static_cast<std::size_t>(warmup_) ||
                      (explore_eps_ > 0 && rng_.uniform() < explore_eps_)))
      actions[i] = static_cast<std::uint8_t>(
          rng_.below(static_cast<std::uint32_t>(std::min(4, arch_.actions))));
    else
      actions[i] = choose_action(last_probabilities_, i, rng_, choice_);
    if (arch_.actions < 5 && walled_in(observations[i], features_)) actions[i] = kStopAction;
  }
}

void SvcA2c::observe(const Transition& t) {
  if (!training_) return;
  // The critic's action input for each tuple: the executed action as a vertex of the
  // simplex (one-hot), or - the paper's literal memory - the probabilities it was drawn from.
  std::vector<nn::Scalar> one_hot(static_cast<std::size_t>(arch_.actions));
  for (int i = 0; i < t.observations.count; ++i) {
    if (t.actions[i] >= arch_.actions) continue;  // a forced STOP (walled_in), not the policy's
    std::span<const nn::Scalar> p(last_probabilities_.col(i).data(), one_hot.size());
    if (replay_action_ == ReplayAction::kSampled) {
      std::fill(one_hot.begin(), one_hot.end(), nn::Scalar(0));
      one_hot.at(t.actions[i]) = 1;
      p = one_hot;
    }
    memory_.push(t.observations[i], p, static_cast<float>(reward_scale_ * t.rewards[i]),
                 t.next_observations[i], t.terminated[i] != 0);
  }
  // Each step of each copy earns replay_ratio samples of training, spent a batch at a time.
  if (memory_.size() >= static_cast<std::size_t>(std::max(warmup_, batch_size_)))
    training_credit_ += replay_ratio_ * t.observations.count;
}

void SvcA2c::learn() {
  for (; training_ && training_credit_ >= batch_size_; training_credit_ -= batch_size_)
    train_batch();
}

void SvcA2c::train_batch() {
  const ReplayBatch b = memory_.sample(batch_size_, rng_);
  encode(
      batch_size_, [&](int j) { return memory_.state(b.slots[j]); }, states_);
  encode(
      batch_size_, [&](int j) { return memory_.next_state(b.slots[j]); }, next_states_);
  const auto n = static_cast<nn::Scalar>(batch_size_);

  // Critic: y = r + gamma * Q_target(s', pi_target(s')), y = r at the end.
  const nn::Matrix next_p = with(
      next_states_, [&](const auto& x) { return target_actor_.forward(x, nn::Mode::kInference); });
  const nn::Matrix next_q = with(next_states_, [&](const auto& x) -> nn::Matrix {
    if (vertices_)
      return (next_p.array() * target_critic_.vertex_values(x, nn::Mode::kInference).array())
          .colwise()
          .sum()
          .matrix();
    return target_critic_.forward(x, next_p, nn::Mode::kInference);
  });
  const nn::Matrix y =
      (b.rewards.array() + static_cast<nn::Scalar>(gamma_) * (1 - b.ends.array()) * next_q.array())
          .matrix();
  critic_.zero_grad();
  const nn::Matrix q = with(states_, [&](const auto& x) {
    return critic_.forward(x, b.probabilities, nn::Mode::kTrain);
  });
  critic_.backward(nn::mse(q, y).grad);
  critic_optimizer_.step(critic_.parameters());

  // Actor: ascend Q(s, pi(s)) along the critic's gradient at its probability input.
  actor_.zero_grad();
  const nn::Matrix p =
      with(states_, [&](const auto& x) { return actor_.forward(x, nn::Mode::kTrain); });
  nn::Matrix grad_p;
  if (vertices_) {
    grad_p = with(states_,
                  [&](const auto& x) { return critic_.vertex_values(x, nn::Mode::kInference); }) *
             (-1 / n);
  } else {
    with(states_, [&](const auto& x) { return critic_.forward(x, p, nn::Mode::kEval); });
    grad_p = critic_.backward(nn::Matrix::Constant(1, batch_size_, -1 / n));
  }
  if (ent_coef_ > 0) {
    // d(-ent_coef * H)/dp = ent_coef * (log p + 1), H = -sum p log p.
    grad_p.array() +=
        static_cast<nn::Scalar>(ent_coef_) / n * (p.array().max(nn::Scalar(1e-8)).log() + 1);
  }
  actor_.backward(grad_p, false);
  actor_optimizer_.step(actor_.parameters());
  critic_.zero_grad();  // the actor's pass left gradients in the critic; they are not its own

  nn::soft_update(target_actor_.parameters(), actor_.parameters(), tau_);
  nn::soft_update(target_critic_.parameters(), critic_.parameters(), tau_);
  ++updates_;
}

// Everything the next batch depends on is kept, the replay memory too (its tuples are
// independent, so a resumed run samples from it as the interrupted one would have).
void SvcA2c::save(nn::CheckpointWriter& w) {
  w.add("actor", actor_);
  w.add("critic.state", critic_.state_branch());
  w.add("critic.action", critic_.action_branch());
  w.add("critic.head", critic_.head());
  w.add("target_actor", target_actor_);
  w.add("target_critic.state", target_critic_.state_branch());
  w.add("target_critic.action", target_critic_.action_branch());
  w.add("target_critic.head", target_critic_.head());
  w.add("actor_optimizer", actor_optimizer_);
  w.add("critic_optimizer", critic_optimizer_);
  w.add("rng", rng_);
  w.set_counter("updates", updates_);
  w.set_number("training_credit", training_credit_);
  memory_.save((*w.message().mutable_replay_memories())["memory"]);
}

void SvcA2c::load(const nn::CheckpointReader& r) {
  const auto& memories = r.message().replay_memories();
  const auto memory = memories.find("memory");
  if (memory == memories.end())
    throw nn::CheckpointError(r.path() + ": checkpoint has no replay memory 'memory'");
  try {
    memory_.check(memory->second);
  } catch (const std::invalid_argument& e) {
    throw nn::CheckpointError(r.path() + ": " + e.what());
  }
  nn::Restore(r)
      .network("actor", actor_)
      .network("critic.state", critic_.state_branch())
      .network("critic.action", critic_.action_branch())
      .network("critic.head", critic_.head())
      .network("target_actor", target_actor_)
      .network("target_critic.state", target_critic_.state_branch())
      .network("target_critic.action", target_critic_.action_branch())
      .network("target_critic.head", target_critic_.head())
      .optimizer("actor_optimizer", actor_optimizer_, actor_.parameters())
      .optimizer("critic_optimizer", critic_optimizer_, critic_.parameters())
      .rng("rng", rng_)
      .counter("updates", updates_)
      .number("training_credit", training_credit_)
      .then([this, &saved = memory->second] { memory_.load(saved); })
      .apply();
}

}  // namespace svc::agent
