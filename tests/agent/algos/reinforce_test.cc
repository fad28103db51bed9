// REINFORCE's returns and its bounded memory, driven with made-up transitions (no server):
// what reaches the learner is exactly the discounted return of each step's own episode.
#include "svc/agent/reinforce.h"

#include <catch2/catch.hpp>
#include <cmath>
#include <vector>

using namespace svc::agent;

namespace {

constexpr int kObservation = 4 * 11 * 11;

AgentOptions options(int copies, int horizon) {
  AgentOptions o;
  for (int d : {4, 11, 11}) o.spec.add_observation_shape(d);
  o.spec.set_num_actions(5);
  o.num_copies = copies;
  o.seed = 7;
  o.parameters.set("gamma", "0.5");
  o.parameters.set("reward_scale", "1");
  o.parameters.set("horizon", std::to_string(horizon));
  o.parameters.set("batch_steps", "16");
  return o;
}

// Drives every copy through one step with the same reward and flags.
struct Driver {
  int copies;
  std::vector<std::uint8_t> obs, next, actions, terminated, truncated;
  std::vector<float> rewards;
  explicit Driver(int n)
      : copies(n),
        obs(static_cast<std::size_t>(n) * kObservation, 150),   // all dirt
        next(static_cast<std::size_t>(n) * kObservation, 255),  // all clean
        actions(n, 0),
        terminated(n, 0),
        truncated(n, 0),
        rewards(n, 0) {}
  void step(Agent& agent, float reward, bool term = false, bool trunc = false) {
    std::fill(rewards.begin(), rewards.end(), reward);
    std::fill(terminated.begin(), terminated.end(), term);
    std::fill(truncated.begin(), truncated.end(), trunc);
    const Observations o{obs, copies, kObservation};
    agent.act(o, actions);
    agent.observe(Transition{o, actions, rewards, terminated, truncated,
                             Observations{next, copies, kObservation}});
  }
};

}  // namespace

TEST_CASE("reinforce learns from each episode's own discounted returns") {
  auto o = options(1, 1000);
  Reinforce agent(o);
  Driver d(1);
  d.step(agent, 1);
  d.step(agent, 2);
  REQUIRE(agent.waiting_returns().empty());  // not final before the episode ends
  d.step(agent, 3, /*terminated=*/true);
  // No bootstrap after a termination: 2.75, 3.5, 3.
  REQUIRE(std::vector<double>(agent.waiting_returns().begin(), agent.waiting_returns().end()) ==
          std::vector<double>{2.75, 3.5, 3});

  // The next episode's returns owe nothing to the last one's rewards; its truncation is
  // completed with v(final observation).
  d.step(agent, 10);
  d.step(agent, 20, false, /*truncated=*/true);
  const double v = agent.value(std::span<const std::uint8_t>(d.next.data(), kObservation));
  const auto w = agent.waiting_returns();
  REQUIRE(w.size() == 5);
  REQUIRE(w[4] == Approx(20 + 0.5 * v));
  REQUIRE(w[3] == Approx(10 + 0.5 * (20 + 0.5 * v)));
}

TEST_CASE("reinforce keeps at most 2 x horizon steps a copy, however long the episode") {
  constexpr int kHorizon = 40, kCopies = 3, kSteps = 1000;
  auto o = options(kCopies, kHorizon);
  Reinforce agent(o);
  Driver d(kCopies);
  std::size_t most = 0;
  for (int t = 0; t < kSteps; ++t) {
    d.step(agent, 1);
    agent.learn();
    most = std::max(most, agent.pending_steps());
  }
  REQUIRE(most <= 2u * kHorizon * kCopies);
  // It learned along the way (no episode ever ended), from mini-batches of 16.
  REQUIRE(agent.updates() >= (kSteps * kCopies - 2 * kHorizon * kCopies) / 16 - 1);
  // Each handed-over return saw at least `horizon` rewards of 1 and the baseline after them:
  // within 0.5^40 of 1 / (1 - 0.5) = 2 whatever the baseline says.
  for (double g : agent.waiting_returns()) REQUIRE(std::abs(g - 2) < 1e-6);
}
