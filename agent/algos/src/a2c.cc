#include "svc/agent/a2c.h"

#include "svc/agent/returns.h"
#include "svc/nn/mse.h"
#include "svc/nn/policy_gradient.h"
#include "svc/nn/rmsprop.h"

namespace svc::agent {
namespace {

// SB3's A2C defaults: n_steps, gamma, gae_lambda, lr, vf_coef, ent_coef, max_grad_norm (and the
// salt of the initial weights' seed).
constexpr OnPolicyDefaults kDefaults = {5, 0.99, 1.0, 7e-4, 0.5, 0.01, 0.5, 0xA2C0A2C0ULL};

}  // namespace

A2c::A2c(AgentOptions& o)
    : OnPolicyActorCritic("a2c", o, kDefaults,
                          std::make_unique<nn::RmsProp>(nn::RmsPropOptions{
                              .alpha = o.parameters.number("rms_alpha", 0.99),
                              .epsilon = o.parameters.number("rms_eps", 1e-5)})) {
  reuse_acting_pass_ = true;
}

void A2c::update() {
  const OnPolicyRollout& rollout = update_rollout();
  const ActionShaping& shaping = update_shaping();
  const int n = rollout.samples();
  clear_gradients();
  std::vector<nn::Scalar> next_values;
  nn::Matrix values, logits;
  side_by_side(
      [&] {
        // The bootstrap values first: a forward pass keeps its input for backward(), so the
        // training pass must be the critic's last before it.
        next_values = rollout.next_values(critic_);
        values = rollout_pass(critic_, critic_layers_, nn::Mode::kTrain);
      },
      [&] {
        logits = rollout_pass(actor_, actor_layers_, nn::Mode::kTrain);
        for (int k = 0; k < n; ++k) shaping.apply(logits, k, static_cast<std::size_t>(k));
      });
  const Advantages a = estimate_advantages(
      rollout.view(std::span<const nn::Scalar>(values.data(), static_cast<std::size_t>(n)),
                   next_values),
      gamma_, gae_lambda_);

  // A forced STOP (walled_in) is no choice of the policy's: no advantage (OnPolicyRollout).
  std::vector<nn::Scalar> advantages = a.advantages;
  for (int k = 0; k < n; ++k)
    if (rollout.forced()[static_cast<std::size_t>(k)]) advantages[static_cast<std::size_t>(k)] = 0;
  side_by_side(
      [&] {
        const auto vf = nn::mse(values, Eigen::Map<const nn::Matrix>(a.returns.data(), 1, n));
        critic_.backward(vf.grad * static_cast<nn::Scalar>(vf_coef_), false);
      },
      [&] {
        const auto pg = nn::policy_gradient(logits, rollout.actions(), advantages, ent_coef_);
        actor_.backward(pg.grad, false);
      });
  clip_and_step();
}

}  // namespace svc::agent
