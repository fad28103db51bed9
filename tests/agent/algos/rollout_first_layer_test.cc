// What an on-policy learner gathers of a rollout's first layer step by step - act()'s steps
// as they come, the rest computed from the rollout's inputs - is the first layer of the
// whole rollout; after clear() (new weights) every step is computed again.
#include "svc/agent/rollout_first_layer.h"

#include <catch2/catch.hpp>

#include "svc/nn/mlp.h"

using namespace svc;

namespace {

// `steps` x `copies` columns of 20 inputs, a few ones each.
nn::SparseBatch rollout_inputs(int steps, int copies) {
  nn::SparseBatch x(20);
  for (int k = 0; k < steps * copies; ++k) {
    for (int i = k % 3; i < 20; i += 3 + k % 4) x.add(i);
    x.end_column();
  }
  return x;
}

}  // namespace

TEST_CASE("A rollout's first layer gathered step by step is the first layer of the whole") {
  constexpr int kSteps = 4, kCopies = 3;
  nn::Rng rng(3);
  nn::Sequential net = nn::make_mlp(20, {16, 8}, 5, rng);
  const nn::SparseBatch x = rollout_inputs(kSteps, kCopies);
  const nn::Matrix whole = net.forward_first(x, 0, x.cols());

  agent::RolloutFirstLayer first;
  // act()'s pass of step 2, then the learn() slot's fill of the steps known so far (0 and 1),
  // then the rest at the update.
  first.set(2, kSteps, kCopies, net.forward_first(x, 2 * kCopies, kCopies));
  first.fill(net, x, 2, kSteps, kCopies);
  first.fill(net, x, kSteps, kSteps, kCopies);
  REQUIRE(first.output() == whole);
  REQUIRE(net.forward_rest(x, first.output(), nn::Mode::kEval) == net.forward(x, nn::Mode::kEval));

  // New weights: what was gathered is stale until cleared and computed again.
  net.parameters()[0].value->array() += 0.25;
  first.fill(net, x, kSteps, kSteps, kCopies);
  REQUIRE(first.output() == whole);
  first.clear();
  first.fill(net, x, kSteps, kSteps, kCopies);
  REQUIRE(first.output() == net.forward_first(x, 0, x.cols()));
  REQUIRE_FALSE(first.output() == whole);

  REQUIRE_THROWS_AS(first.set(kSteps, kSteps, kCopies, whole.leftCols(kCopies)),
                    std::invalid_argument);
  REQUIRE_THROWS_AS(first.set(0, kSteps, kCopies, whole.leftCols(2)), std::invalid_argument);
}
