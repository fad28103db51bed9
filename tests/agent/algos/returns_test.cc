// The learners' training targets against numbers worked out by hand (gamma 0.5, so every
// figure is exact in binary).
#include "svc/agent/returns.h"

#include <catch2/catch.hpp>
#include <vector>

using namespace svc::agent;
using svc::nn::Scalar;

namespace {

// Never read: a bootstrap value the rollout must not use.
constexpr Scalar kUnused = 999;

struct Case {
  int steps = 3, copies = 1;
  std::vector<float> rewards{1, 2, 3};
  std::vector<std::uint8_t> terminated{0, 0, 0}, truncated{0, 0, 0};
  std::vector<Scalar> values{0.5, 0.25, 0.125};
  std::vector<Scalar> next_values{kUnused, kUnused, 4};

  Advantages run(double lambda = 1.0) const {
    return estimate_advantages(
        Rollout{steps, copies, rewards, terminated, truncated, values, next_values}, 0.5, lambda);
  }
};

void require_returns(const Advantages& a, const std::vector<double>& returns,
                     const std::vector<Scalar>& values) {
  REQUIRE(a.returns.size() == returns.size());
  for (std::size_t k = 0; k < returns.size(); ++k) {
    CAPTURE(k);
    REQUIRE(a.returns[k] == Approx(returns[k]));
    REQUIRE(a.advantages[k] == Approx(returns[k] - values[k]));
  }
}

}  // namespace

TEST_CASE("a2c's n-step returns bootstrap from the critic at the rollout's end") {
  const Case c;
  // R2 = 3 + 0.5 * 4 = 5, R1 = 2 + 0.5 * 5 = 4.5, R0 = 1 + 0.5 * 4.5 = 3.25
  require_returns(c.run(), {3.25, 4.5, 5}, c.values);
}

TEST_CASE("a2c's returns stop at a termination and nothing crosses into the next episode") {
  Case c;
  c.terminated = {0, 1, 0};
  // R1 = 2 (no bootstrap, and not the next episode's v(s2) = 0.125 or its rewards),
  // R0 = 1 + 0.5 * 2 = 2; step 2 belongs to the new episode: R2 = 3 + 0.5 * 4 = 5.
  require_returns(c.run(), {2, 2, 5}, c.values);
}

TEST_CASE("a2c's returns bootstrap a truncated episode from its final observation") {
  Case c;
  c.truncated = {0, 1, 0};
  c.next_values = {kUnused, 8, 4};  // v(final observation of the truncated episode) = 8
  // R1 = 2 + 0.5 * 8 = 6 (not v(s2), the new episode's first state), R0 = 1 + 0.5 * 6 = 4.
  require_returns(c.run(), {4, 6, 5}, c.values);
}

TEST_CASE("a2c's returns keep copies apart (sample k = t * copies + i)") {
  Case c;
  c.steps = 2;
  c.copies = 2;
  c.rewards = {1, 10, 2, 20};   // copy 0: 1, 2; copy 1: 10, 20
  c.terminated = {0, 1, 0, 0};  // copy 1 ends at step 0
  c.truncated = {0, 0, 0, 0};
  c.values = {0.5, 0.5, 0.25, 0.25};
  c.next_values = {kUnused, kUnused, 4, 6};
  // copy 0: R1 = 2 + 0.5 * 4 = 4, R0 = 1 + 0.5 * 4 = 3
  // copy 1: R0 = 10 (terminated), R1 = 20 + 0.5 * 6 = 23
  require_returns(c.run(), {3, 10, 4, 23}, c.values);
}

TEST_CASE("Generalised advantage estimation with lambda below 1") {
  const Case c;
  // delta2 = 3 + 0.5*4 - 0.125 = 4.875, delta1 = 2 + 0.5*0.125 - 0.25 = 1.8125,
  // delta0 = 1 + 0.5*0.25 - 0.5 = 0.625; A = delta + 0.5*0.5*A_next.
  const Advantages a = c.run(0.5);
  REQUIRE(a.advantages[2] == Approx(4.875));
  REQUIRE(a.advantages[1] == Approx(1.8125 + 0.25 * 4.875));
  REQUIRE(a.advantages[0] == Approx(0.625 + 0.25 * (1.8125 + 0.25 * 4.875)));
  REQUIRE(a.returns[0] == Approx(a.advantages[0] + 0.5));
}

TEST_CASE("Rollout arrays of the wrong size are refused") {
  Case c;
  c.values.pop_back();
  REQUIRE_THROWS_AS(c.run(), std::invalid_argument);
}

TEST_CASE("reinforce's discounted returns, completed by the bootstrap value") {
  const std::vector<float> r{1, 2, 3};
  // Terminated: G2 = 3, G1 = 2 + 1.5 = 3.5, G0 = 1 + 1.75 = 2.75.
  const auto g = discounted_returns(r, 0.5, 0.0);
  REQUIRE(g == std::vector<Scalar>{2.75, 3.5, 3});
  // Truncated with v(s_T) = 4: G2 = 5, G1 = 4.5, G0 = 3.25.
  REQUIRE(discounted_returns(r, 0.5, 4.0) == std::vector<Scalar>{3.25, 4.5, 5});
}
