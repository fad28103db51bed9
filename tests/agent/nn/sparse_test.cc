// A sparse batch through the first layer gives what its dense equivalent gives, forward and
// backward; the agents rely on it for every step they take.
#include "svc/nn/sparse.h"

#include <catch2/catch.hpp>
#include <vector>

#include "gradient_check.h"
#include "svc/nn/dense.h"
#include "svc/nn/mlp.h"
#include "svc/nn/split_dense.h"

using namespace svc::nn;
using svc::nn::test::random_matrix;

namespace {

// Three columns of 7 inputs: a one-hot-like column, one with other values, an empty one.
SparseBatch example() {
  SparseBatch x(7);
  x.add(0);
  x.add(3);
  x.add(6);
  x.end_column();
  x.add(2, Scalar(0.5));
  x.add(5, Scalar(-2));
  x.end_column();
  x.end_column();
  return x;
}

}  // namespace

TEST_CASE("A sparse batch holds its columns") {
  const SparseBatch x = example();
  REQUIRE(x.rows() == 7);
  REQUIRE(x.cols() == 3);
  REQUIRE(x.nonzeros() == 5);
  Matrix d = Matrix::Zero(7, 3);
  d(0, 0) = d(3, 0) = d(6, 0) = 1;
  d(2, 1) = 0.5;
  d(5, 1) = -2;
  REQUIRE(x.to_dense() == d);

  SparseBatch both = example();
  both.append(example());
  REQUIRE(both.cols() == 6);
  REQUIRE(both.to_dense().rightCols(3) == d);
  REQUIRE_THROWS_AS(both.append(SparseBatch(8)), std::invalid_argument);
}

TEST_CASE("Gathering columns gives a minibatch of those columns, in the order asked") {
  const SparseBatch x = example();
  const Matrix d = x.to_dense();
  const std::vector<int> columns = {2, 0, 1, 0};
  const SparseBatch g = x.gather(columns);
  REQUIRE(g.rows() == 7);
  REQUIRE(g.cols() == 4);
  REQUIRE(g.nonzeros() == 0 + 3 + 2 + 3);
  for (int j = 0; j < 4; ++j) {
    CAPTURE(j);
    REQUIRE(g.to_dense().col(j) == d.col(columns[static_cast<std::size_t>(j)]));
  }
  // A gathered batch is a batch like any other: it can grow and be gathered again.
  SparseBatch more = g.gather(std::vector<int>{1});
  more.append(x.gather(std::vector<int>{1}));
  REQUIRE(more.cols() == 2);
  REQUIRE(more.to_dense().col(0) == d.col(0));
  REQUIRE(more.to_dense().col(1) == d.col(1));
  REQUIRE(x.gather(std::vector<int>{}).cols() == 0);
  REQUIRE_THROWS_AS(x.gather(std::vector<int>{3}), std::out_of_range);
  REQUIRE_THROWS_AS(x.gather(std::vector<int>{-1}), std::out_of_range);
}

TEST_CASE("Dense on a sparse batch: the same output and weight gradients as on its dense form") {
  Rng rng(5);
  Dense sparse_layer(7, 4, Init::kHeNormal, rng);
  Dense dense_layer = sparse_layer;  // the same weights
  const SparseBatch x = example();
  const Matrix y_sparse = sparse_layer.forward(x, Mode::kTrain);
  const Matrix y_dense = dense_layer.forward(x.to_dense(), Mode::kTrain);
  REQUIRE(y_sparse.isApprox(y_dense, 1e-12));

  const Matrix g = random_matrix(4, 3, rng);
  sparse_layer.parameters()[0].grad->setZero();
  dense_layer.parameters()[0].grad->setZero();
  sparse_layer.backward(g, /*need_input_grad=*/false);
  dense_layer.backward(g, /*need_input_grad=*/false);
  for (std::size_t p = 0; p < 2; ++p) {
    CAPTURE(p);
    REQUIRE(sparse_layer.parameters()[p].grad->isApprox(*dense_layer.parameters()[p].grad, 1e-12));
  }
  // The input of a sparse batch is data: asking for its gradient is a programming error.
  sparse_layer.forward(x, Mode::kTrain);
  REQUIRE_THROWS_AS(sparse_layer.backward(g, true), std::logic_error);
}

TEST_CASE("A network takes a sparse batch through its first layer") {
  Rng rng(6);
  Sequential net = make_mlp(7, {8, 5}, 3, rng);
  const SparseBatch x = example();
  REQUIRE(net.forward(x, Mode::kEval).isApprox(net.forward(x.to_dense(), Mode::kEval), 1e-12));
}

TEST_CASE("A sparse batch of the wrong size or with an index out of range is refused") {
  Rng rng(7);
  Dense layer(6, 2, Init::kHeNormal, rng);
  REQUIRE_THROWS_AS(layer.forward(example(), Mode::kEval), std::invalid_argument);
  SparseBatch bad(6);
  bad.add(6);
  bad.end_column();
  REQUIRE_THROWS_AS(layer.forward(bad, Mode::kEval), std::invalid_argument);
}

TEST_CASE("A split layer is its two halves side by side, on dense and sparse input") {
  Rng rng(8);
  SplitDense split(4, 3, 3, 2, Init::kHeNormal, rng);
  // The same weights as two separate layers.
  Dense a(4, 3, Init::kHeNormal, rng), b(3, 2, Init::kHeNormal, rng);
  auto p = split.parameters();
  REQUIRE(p.size() == 4);
  REQUIRE(p[0].name == "a.weight");
  *a.parameters()[0].value = *p[0].value;
  *a.parameters()[1].value = *p[1].value;
  *b.parameters()[0].value = *p[2].value;
  *b.parameters()[1].value = *p[3].value;

  const SparseBatch x = example();  // 7 inputs: 4 for a, 3 for b
  const Matrix dense = x.to_dense();
  Matrix expected(5, 3);
  expected.topRows(3) = a.forward(dense.topRows(4), Mode::kTrain);
  expected.bottomRows(2) = b.forward(dense.bottomRows(3), Mode::kTrain);
  REQUIRE(split.forward(dense, Mode::kEval).isApprox(expected, 1e-12));
  REQUIRE(split.forward(x, Mode::kTrain).isApprox(expected, 1e-12));
  REQUIRE(split.output_size(7) == 5);
  REQUIRE(split.describe() == "split(dense(4,3),dense(3,2))");

  const Matrix g = random_matrix(5, 3, rng);
  for (auto& q : split.parameters()) q.grad->setZero();
  for (auto* l : {&a, &b})
    for (auto& q : l->parameters()) q.grad->setZero();
  split.backward(g, false);
  a.backward(g.topRows(3), false);
  b.backward(g.bottomRows(2), false);
  p = split.parameters();
  REQUIRE(p[0].grad->isApprox(*a.parameters()[0].grad, 1e-12));
  REQUIRE(p[2].grad->isApprox(*b.parameters()[0].grad, 1e-12));
  REQUIRE(p[3].grad->isApprox(*b.parameters()[1].grad, 1e-12));
  REQUIRE_THROWS_AS(split.backward(g, true), std::logic_error);
}

TEST_CASE("A pass in two parts - the first layer column by column, then the rest - is the pass") {
  Rng rng(8), same(8);
  Sequential whole = make_mlp(7, {8, 5}, 3, rng);
  Sequential parts = make_mlp(7, {8, 5}, 3, same);  // the same weights
  REQUIRE(parts.layers_by_columns(1) == 2);  // the first and its ReLU; the next Dense needs 4s
  SparseBatch x = example();
  x.append(example());  // six columns
  // The first layer's columns computed apart and out of order, as a learner gathers them.
  Matrix first(8, 6);
  for (int j : {3, 0, 5, 1, 4, 2}) first.col(j) = parts.forward_first(x, j, 1);
  first.middleCols(2, 3) = parts.forward_first(x, 2, 3);
  const Matrix expected = whole.forward(x, Mode::kTrain);
  const Matrix got = parts.forward_rest(x, {&first, 1}, Mode::kTrain);
  REQUIRE(got == expected);  // bit for bit

  const Matrix g = random_matrix(3, 6, rng);
  svc::nn::test::require_same_gradients(whole, parts, g);
  // An inference pass keeps nothing for a backward pass, as forward() in kInference.
  REQUIRE(parts.forward_rest(x, {&first, 1}, Mode::kInference) ==
          whole.forward(x, Mode::kInference));
  REQUIRE_THROWS_AS(parts.backward(g, false), std::logic_error);

  REQUIRE_THROWS_AS(parts.forward_first(x, 5, 2), std::out_of_range);
  const Matrix narrow = first.leftCols(5);
  REQUIRE_THROWS_AS(parts.forward_rest(x, {&narrow, 1}, Mode::kTrain), std::invalid_argument);
  Sequential split = make_split_mlp(7, 4, 8, 2, {5}, 3, rng, 1.0);
  REQUIRE(split.layers_by_columns(4) == 0);
  REQUIRE_THROWS_AS(split.forward_first(x, 0, 1), std::logic_error);
}
