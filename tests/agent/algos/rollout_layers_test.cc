// What an on-policy learner gathers of a rollout step by step - act()'s passes as they come,
// the rest computed from the rollout's inputs - is the pass over the whole rollout, bit for
// bit, forward and backward; after clear() (new weights) every step is computed again.
#include "svc/agent/rollout_layers.h"

#include <catch2/catch.hpp>

#include "nn/gradient_check.h"
#include "svc/nn/mlp.h"

using namespace svc;

namespace {

// `steps` x `copies` columns of `inputs` inputs, a few ones each.
nn::SparseBatch rollout_inputs(int steps, int copies, int inputs = 20) {
  nn::SparseBatch x(inputs);
  for (int k = 0; k < steps * copies; ++k) {
    for (int i = k % 3; i < inputs; i += 3 + k % 4) x.add(i);
    x.end_column();
  }
  return x;
}

// The learners' pass and its gradients, gathered step by step against the pass over the
// whole batch, for a network built twice from the same seed.
void require_gathered_is_whole(int inputs, std::vector<int> hidden, int outputs, int steps,
                               int copies) {
  nn::Rng rng(5), same(5), grads(6);
  nn::Sequential whole = nn::make_mlp(inputs, hidden, outputs, rng);
  nn::Sequential parts = nn::make_mlp(inputs, hidden, outputs, same);
  const nn::SparseBatch x = rollout_inputs(steps, copies, inputs);
  const int depth = parts.layers_by_columns(copies);
  REQUIRE(depth == static_cast<int>(parts.size()));  // every layer, gathered

  agent::RolloutLayers layers;
  // The steps out of order, as act() and the learn() slot leave them.
  for (int t = steps - 1; t >= 0; t -= 2)
    layers.set(t, steps, copies, parts.forward_leading(x, t * copies, copies, depth));
  layers.fill(parts, x, steps, steps, copies, depth);
  const nn::Matrix expected = whole.forward(x, nn::Mode::kTrain);
  REQUIRE(parts.forward_rest(x, layers.outputs(), nn::Mode::kTrain) == expected);

  nn::test::require_same_gradients(whole, parts, nn::test::random_matrix(outputs, x.cols(), grads));
}

}  // namespace

TEST_CASE("A rollout's first layer gathered step by step is the first layer of the whole") {
  constexpr int kSteps = 4, kCopies = 3;
  nn::Rng rng(3);
  nn::Sequential net = nn::make_mlp(20, {16, 8}, 5, rng);
  const nn::SparseBatch x = rollout_inputs(kSteps, kCopies);
  const nn::Matrix whole = net.forward_first(x, 0, x.cols());
  // Three copies a step: only the first layer (which sums each column on its own) and the
  // ReLU after it.
  REQUIRE(net.layers_by_columns(kCopies) == 2);

  agent::RolloutLayers first;
  // act()'s pass of step 2, then the learn() slot's fill of the steps known so far (0 and 1),
  // then the rest at the update.
  first.set(2, kSteps, kCopies, net.forward_leading(x, 2 * kCopies, kCopies, 1));
  first.fill(net, x, 2, kSteps, kCopies, 1);
  first.fill(net, x, kSteps, kSteps, kCopies, 1);
  REQUIRE(first.outputs().size() == 1);
  REQUIRE(first.outputs()[0] == whole);
  REQUIRE(net.forward_rest(x, first.outputs(), nn::Mode::kEval) == net.forward(x, nn::Mode::kEval));

  // New weights: what was gathered is stale until cleared and computed again.
  net.parameters()[0].value->array() += 0.25;
  first.fill(net, x, kSteps, kSteps, kCopies, 1);
  REQUIRE(first.outputs()[0] == whole);
  first.clear();
  first.fill(net, x, kSteps, kSteps, kCopies, 1);
  REQUIRE(first.outputs()[0] == net.forward_first(x, 0, x.cols()));
  REQUIRE_FALSE(first.outputs()[0] == whole);

  const nn::Matrix step = whole.leftCols(kCopies);
  REQUIRE_THROWS_AS(first.set(kSteps, kSteps, kCopies, {&step, 1}), std::invalid_argument);
  const nn::Matrix narrow = whole.leftCols(2);
  REQUIRE_THROWS_AS(first.set(0, kSteps, kCopies, {&narrow, 1}), std::invalid_argument);
  // More layers than give the same bits three columns at a time: refused, not rounded.
  REQUIRE_THROWS_AS(net.forward_leading(x, 0, kCopies, 3), std::logic_error);
}

TEST_CASE("The learners' networks gathered layer by layer, 16 or 4 copies a step, are the pass") {
  // a2c's actor and critic on a 12 x 12 one-hot input (256, 64 units; 5 and 1 outputs), a
  // rollout of 16 steps of 16 copies; and 4 copies, the fewest whole panels.
  require_gathered_is_whole(600, {256, 64}, 5, 16, 16);
  require_gathered_is_whole(600, {256, 64}, 1, 16, 16);
  require_gathered_is_whole(600, {256, 64}, 5, 8, 4);
  require_gathered_is_whole(600, {256, 64}, 1, 8, 4);
  require_gathered_is_whole(300, {64, 32}, 4, 5, 12);
}

TEST_CASE("Only layers that keep a column's bits in any batch are gathered") {
  nn::Rng rng(2);
  const nn::Sequential net = nn::make_mlp(20, {256, 64}, 5, rng);
  CHECK(net.layers_by_columns(16) == 5);  // dense, relu, dense, relu, dense
  CHECK(net.layers_by_columns(4) == 5);
  CHECK(net.layers_by_columns(1) == 2);  // one column is a matrix-vector product
  CHECK(net.layers_by_columns(6) == 2);  // a panel of 4 and a rest of 2
  CHECK(net.layers_by_columns(0) == 0);
  // Products this small are summed coefficient by coefficient, in another order.
  const nn::Sequential tiny = nn::make_mlp(20, {8, 5}, 3, rng);
  CHECK(tiny.layers_by_columns(4) == 2);  // dense and relu; dense(8,5) on 4 columns is not
  const nn::Sequential split = nn::make_split_mlp(20, 12, 16, 4, {8}, 3, rng, 1.0);
  CHECK(split.layers_by_columns(16) == 0);
}
