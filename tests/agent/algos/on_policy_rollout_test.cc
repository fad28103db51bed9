// The rollout an on-policy learner (a2c, ppo) learns from: which samples bootstrap from where
// their action led (a truncation, the rollout's last step, never a termination), forced
// STOPs kept as move 0 without reward, and the rollout's bounds.
#include "svc/agent/on_policy_rollout.h"

#include <catch2/catch.hpp>
#include <vector>

#include "svc/nn/dense.h"

using namespace svc::agent;
using svc::nn::Scalar;

namespace {

// One-cell windows: a sample's input is its cell kind's one-hot channel alone.
FeatureSpec one_cell() {
  FeatureSpec f;
  f.encoding = Encoding::kCellOneHot;
  f.frames = f.frames_used = 1;
  f.frame_cells = 1;
  f.side = 1;
  return f;
}

constexpr std::uint8_t kWall = 0, kHeavy = 29, kDirt = 150, kVisited = 226, kClean = 255;

// Tells the kinds apart: v = 10 (wall), 20 (heavy dirt), 30 (dirt), 40 (clean), 50 (visited).
svc::nn::Sequential kind_critic() {
  svc::nn::Rng rng(1);
  svc::nn::Sequential critic(5);
  auto& d = critic.add<svc::nn::Dense>(5, 1, svc::nn::Init::kHeNormal, rng);
  d.weight() << 10, 20, 30, 40, 50;
  d.bias().setZero();
  return critic;
}

struct Step {
  std::vector<std::uint8_t> now, next, actions, terminated, truncated;
  std::vector<float> rewards;
  void add_to(OnPolicyRollout& r, const FeatureSpec& f, bool last) const {
    const Observations obs{now, static_cast<int>(now.size()), 1};
    svc::nn::SparseBatch inputs;
    to_sparse_features(obs, f, inputs);
    r.add(inputs,
          Transition{obs, actions, rewards, terminated, truncated,
                     Observations{next, static_cast<int>(next.size()), 1}},
          f, 4, 0.5, last);
  }
};

}  // namespace

TEST_CASE("A rollout bootstraps at truncations and at its end, never at a termination") {
  const FeatureSpec f = one_cell();
  OnPolicyRollout r;
  // Copy 0 is truncated at step 0, copy 1 is forced to STOP (action 4) there and terminates
  // at step 1, the rollout's last step.
  const Step first{{kClean, kDirt}, {kVisited, kHeavy}, {1, 4}, {0, 0}, {1, 0}, {1, -3}};
  const Step second{{kWall, kHeavy}, {kDirt, kClean}, {2, 3}, {0, 1}, {0, 0}, {2, 5}};
  first.add_to(r, f, false);
  second.add_to(r, f, true);
  REQUIRE(r.steps() == 2);
  REQUIRE(r.copies() == 2);
  REQUIRE(r.samples() == 4);

  auto critic = kind_critic();
  const svc::nn::Matrix v = critic.forward(r.states(), svc::nn::Mode::kInference);
  REQUIRE(std::vector<Scalar>(v.data(), v.data() + 4) == std::vector<Scalar>{40, 30, 10, 20});
  // Copy 0's truncated episode from its final observation (visited), copy 0 again at the
  // rollout's end (dirt); copy 1 terminated: nothing.
  const auto next = r.next_values(critic);
  REQUIRE(next == std::vector<Scalar>{50, 0, 30, 0});

  REQUIRE(std::vector<std::uint8_t>(r.actions().begin(), r.actions().end()) ==
          std::vector<std::uint8_t>{1, 0, 2, 3});
  REQUIRE(std::vector<std::uint8_t>(r.forced().begin(), r.forced().end()) ==
          std::vector<std::uint8_t>{0, 1, 0, 0});
  const std::vector<Scalar> values(v.data(), v.data() + 4);
  const Rollout view = r.view(values, next);
  REQUIRE(std::vector<float>(view.rewards.begin(), view.rewards.end()) ==
          std::vector<float>{0.5f, 0.0f, 1.0f, 2.5f});
  REQUIRE(view.terminated[3] == 1);
  REQUIRE(view.truncated[0] == 1);
  REQUIRE_THROWS_AS(r.view(std::vector<Scalar>(3), next), std::invalid_argument);

  // After clear() the next step starts a new rollout, of another number of copies too.
  r.clear();
  const Step lone{{kDirt}, {kDirt}, {0}, {0}, {0}, {1}};
  lone.add_to(r, f, false);
  REQUIRE(r.samples() == 1);
  REQUIRE(r.next_values(critic) == std::vector<Scalar>{0});
  REQUIRE_THROWS_AS(first.add_to(r, f, false), std::invalid_argument);
  REQUIRE(r.samples() == 1);
}
