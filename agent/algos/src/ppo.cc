#include "svc/agent/ppo.h"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <stdexcept>

#include "svc/agent/returns.h"
#include "svc/nn/adam.h"
#include "svc/nn/ppo_loss.h"
#include "svc/nn/softmax.h"

namespace svc::agent {
namespace {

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

// CleanRL's PPO defaults: n_steps, gamma, gae_lambda, lr, vf_coef, ent_coef, max_grad_norm (and the
// salt of the initial weights' seed).
constexpr OnPolicyDefaults kDefaults = {128, 0.99, 0.95, 2.5e-4, 0.5, 0.01, 0.5, 0x9905EEDULL};

}  // namespace

Ppo::Ppo(AgentOptions& o)
    : OnPolicyActorCritic("ppo", o, kDefaults,
                          std::make_unique<nn::Adam>(
                              nn::AdamOptions{.epsilon = o.parameters.number("adam_eps", 1e-5)})),
      epochs_(o.parameters.integer("epochs", 2)),
      minibatches_(o.parameters.integer("minibatches", 4)),
      clip_(o.parameters.number("clip", 0.2)),
      vf_clip_(o.parameters.number("vf_clip", 0.0)),
      target_kl_(o.parameters.number("target_kl", 0.0)),
      normalize_advantage_(o.parameters.integer("normalize_advantage", 1) != 0) {
  // Its minibatches read the rollout's log-probabilities, which act() writes on: no lag.
  if (lagged()) throw std::invalid_argument("ppo: update_lag is a2c's; ppo takes 0 only");
  if (epochs_ < 1) throw std::invalid_argument("ppo: epochs must be at least 1");
  if (minibatches_ < 1) throw std::invalid_argument("ppo: minibatches must be at least 1");
  if (!(clip_ > 0)) throw std::invalid_argument("ppo: clip must be positive");
  if (minibatches_ > n_steps_ * o.num_copies)
    throw std::invalid_argument("ppo: more minibatches than samples in a rollout");
}

nn::Matrix Ppo::probabilities(const nn::Matrix& logits) {
  acting_log_p_ = nn::log_softmax_columns(logits);
  return acting_log_p_.array().exp().matrix();
}

void Ppo::chose(std::span<const std::uint8_t> actions) {
  acting_log_probs_.resize(actions.size());
  for (std::size_t i = 0; i < actions.size(); ++i) {
    // A forced STOP is learned from as move 0 with no advantage (OnPolicyRollout).
    const int learned = actions[i] < acting_log_p_.rows() ? actions[i] : 0;
    acting_log_probs_[i] = acting_log_p_(learned, static_cast<Eigen::Index>(i));
  }
}

void Ppo::kept(bool rollout_start) {
  if (rollout_start) log_probs_.clear();
  log_probs_.insert(log_probs_.end(), acting_log_probs_.begin(), acting_log_probs_.end());
}

void Ppo::update() {
  const int n = rollout_.samples();
  // The critic that the advantages come from is the one before this update: the values of
  // the whole rollout in one pass, and of the observations it bootstraps from.
  const nn::Matrix v = rollout_pass(critic_, critic_layers_, nn::Mode::kInference);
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
      const RatioStats ratio = train_minibatch(
          std::span<const int>(order_).subspan(from, to - from), a.advantages, a.returns, values);
      if (epoch == 0 && m == 0) first_minibatch_ = ratio;
      stop = target_kl_ > 0 && ratio.approx_kl > 1.5 * target_kl_;
    }
    if (stop) break;
  }
}

Ppo::RatioStats Ppo::train_minibatch(std::span<const int> columns,
                                     std::span<const nn::Scalar> advantages,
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
  clear_gradients();
  RatioStats ratio;
  side_by_side(
      [&] {
        const auto value_loss = nn::clipped_value_loss(critic_.forward(batch, nn::Mode::kTrain),
                                                       old_values, ret, vf_clip_);
        critic_.backward(value_loss.grad * static_cast<nn::Scalar>(vf_coef_), false);
      },
      [&] {
        nn::Matrix logits = actor_.forward(batch, nn::Mode::kTrain);
        for (std::size_t j = 0; j < m; ++j)
          shaping_.apply(logits, static_cast<Eigen::Index>(j),
                         static_cast<std::size_t>(columns[j]));
        const auto surrogate =
            nn::clipped_surrogate(logits, actions, old_log_probs, adv, clip_, ent_coef_);
        actor_.backward(surrogate.grad, false);
        ratio = {surrogate.approx_kl, surrogate.clip_fraction};
      });
  clip_and_step();
  return ratio;
}

}  // namespace svc::agent
