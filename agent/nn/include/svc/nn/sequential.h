// A chain of layers, forward in order and backward in reverse.
#pragma once

#include <memory>
#include <span>
#include <string>
#include <vector>

#include "svc/nn/layer.h"

namespace svc::nn {

class Sequential {
 public:
  Sequential() = default;
  explicit Sequential(int input_size) : input_size_(input_size) {}
  Sequential(Sequential&&) = default;
  Sequential& operator=(Sequential&&) = default;

  template <typename L, typename... Args>
  L& add(Args&&... args) {
    auto layer = std::make_unique<L>(std::forward<Args>(args)...);
    L& ref = *layer;
    layers_.push_back(std::move(layer));
    return ref;
  }

  Matrix forward(const Matrix& x, Mode mode);
  // The first layer must take sparse input (Dense); backward() then gives no input gradient.
  Matrix forward(const SparseBatch& x, Mode mode);
  // A forward pass over a sparse batch in two parts, for a learner that computes a rollout's
  // leading layers step by step (act()'s pass, or while the server steps) and trains on all
  // its steps at once; the same bits as forward() over the whole rollout.
  //
  // layers_by_columns(columns): how many leading layers give a column's output with the same
  // bits whether computed `columns` at a time or in the whole batch: 0 unless the first
  // layer is Dense (on sparse input it sums each column on its own), then the first and
  // every next layer that is column_wise(columns) (Dense on batches split at multiples of 4
  // columns, ReLU). forward_first: the first layer's output for columns [first, first +
  // count) of `x`, keeping nothing. forward_leading: the outputs of the first `depth`
  // layers for those columns, each layer keeping nothing (as forward() in kInference).
  // forward_rest: forward(x, mode) given the leading layers' outputs on all of x's columns
  // (forward_leading's, put together): the same result and the same state kept for
  // backward().
  int layers_by_columns(int columns) const;
  Matrix forward_first(const SparseBatch& x, int first, int count) const;
  std::vector<Matrix> forward_leading(const SparseBatch& x, int first, int count, int depth);
  Matrix forward_rest(const SparseBatch& x, std::span<const Matrix> leading, Mode mode);
  Matrix backward(const Matrix& grad_out, bool need_input_grad = true);
  std::vector<Parameter> parameters();
  void zero_grad();
  // Every dropout layer restarts its mask stream from seed + its index.
  void reseed_dropout(std::uint64_t seed);

  // "in=484 | dropout(0.4) | dense(484,512) | relu | ...": what a checkpoint must match.
  std::string describe() const;
  int input_size() const { return input_size_; }
  int output_size() const;
  std::size_t size() const { return layers_.size(); }
  Layer& layer(std::size_t i) { return *layers_[i]; }

 private:
  int input_size_ = 0;
  std::vector<std::unique_ptr<Layer>> layers_;
};

}  // namespace svc::nn
