// Whole networks against finite differences: SVC-A2C's actor and two-input critic (in eval
// mode and in training mode with a fixed dropout mask), and the MLP actor/critic of A2C and
// REINFORCE through their losses.
#include <catch2/catch.hpp>
#include <vector>

#include "gradient_check.h"
#include "svc/agent/svc_a2c_networks.h"
#include "svc/nn/mlp.h"
#include "svc/nn/mse.h"
#include "svc/nn/policy_gradient.h"

using namespace svc::nn;
using svc::agent::SvcA2cArchitecture;
using svc::agent::SvcA2cCritic;
using svc::nn::test::check_gradient;
using svc::nn::test::random_matrix;

namespace {

Matrix random_states(int inputs, int n, Rng& rng) {
  Matrix s = random_matrix(inputs, n, rng);
  return (s.array() * 0.5 + 0.5).matrix();  // grey levels scaled to [0, 1]
}

Matrix random_probabilities(int actions, int n, Rng& rng) {
  Matrix p = (random_matrix(actions, n, rng).array() + 1.5).matrix();
  for (int j = 0; j < n; ++j) p.col(j) /= p.col(j).sum();
  return p;
}

}  // namespace

TEST_CASE("SVC-A2C actor: the whole network's gradient") {
  const SvcA2cArchitecture arch;  // the paper's sizes: 484 -> 512 -> 32 -> 5
  Rng rng(11);
  Sequential actor = svc::agent::make_svc_a2c_actor(arch, rng, 5);
  REQUIRE(actor.describe() ==
          "in=484 | dropout(0.4) | dense(484,512) | relu | dropout(0.4) | dense(512,32) | relu | "
          "dense(32,5) | softmax");
  Matrix s = random_states(arch.inputs, 3, rng);
  const Matrix r = random_matrix(arch.actions, 3, rng);
  for (Mode mode : {Mode::kEval, Mode::kTrain}) {
    auto loss = [&] {
      actor.reseed_dropout(21);
      return static_cast<double>((actor.forward(s, mode).array() * r.array()).sum());
    };
    actor.zero_grad();
    loss();
    const Matrix ds = actor.backward(r, true);
    check_gradient("actor input", s, ds, loss, 60);
    for (auto& p : actor.parameters()) {
      const Matrix g = *p.grad;
      check_gradient("actor " + p.name, *p.value, g, loss, 60);
    }
  }
}

TEST_CASE("SVC-A2C critic: gradients of its parameters and of the probability input") {
  const SvcA2cArchitecture arch;
  Rng rng(12);
  SvcA2cCritic critic(arch, rng, 9);
  const Matrix s = random_states(arch.inputs, 4, rng);
  Matrix p = random_probabilities(arch.actions, 4, rng);
  const Matrix gv = random_matrix(1, 4, rng);
  for (Mode mode : {Mode::kEval, Mode::kTrain}) {
    auto loss = [&] {
      critic.reseed_dropout(31);
      return static_cast<double>((critic.forward(s, p, mode).array() * gv.array()).sum());
    };
    critic.zero_grad();
    loss();
    // The value is the probabilities' expectation of the five outputs.
    const Matrix q = critic.action_values();
    const Matrix v = critic.forward(s, p, Mode::kEval);
    if (mode == Mode::kEval)
      for (int j = 0; j < 4; ++j) REQUIRE(v(0, j) == Approx(q.col(j).dot(p.col(j))));
    critic.zero_grad();
    loss();
    const Matrix dp = critic.backward(gv);
    check_gradient("critic probabilities", p, dp, loss);
    for (auto& prm : critic.parameters()) {
      const Matrix g = *prm.grad;
      check_gradient("critic " + prm.name, *prm.value, g, loss, 60);
    }
  }
}

TEST_CASE("MLP actor through the policy-gradient loss, MLP critic through MSE") {
  Rng rng(13);
  Sequential actor = make_mlp(484, {64, 32}, 5, rng, 0.01);
  Sequential critic = make_mlp(484, {64, 32}, 1, rng);
  const Matrix s = random_states(484, 6, rng);
  const std::vector<std::uint8_t> actions = {0, 1, 2, 3, 4, 1};
  const std::vector<Scalar> adv = {1.0, -2.0, 0.5, 0.3, -0.1, 1.2};
  auto pg_loss = [&] {
    return policy_gradient(actor.forward(s, Mode::kTrain), actions, adv, 0.01).loss;
  };
  actor.zero_grad();
  actor.backward(policy_gradient(actor.forward(s, Mode::kTrain), actions, adv, 0.01).grad, false);
  for (auto& p : actor.parameters()) {
    const Matrix g = *p.grad;
    check_gradient("mlp actor " + p.name, *p.value, g, pg_loss, 60);
  }
  const Matrix target = random_matrix(1, 6, rng, 5.0);
  auto v_loss = [&] { return mse(critic.forward(s, Mode::kTrain), target).loss; };
  critic.zero_grad();
  critic.backward(mse(critic.forward(s, Mode::kTrain), target).grad, false);
  for (auto& p : critic.parameters()) {
    const Matrix g = *p.grad;
    check_gradient("mlp critic " + p.name, *p.value, g, v_loss, 60);
  }
}
