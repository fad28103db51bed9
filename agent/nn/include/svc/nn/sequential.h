// A chain of layers, forward in order and backward in reverse.
#pragma once

#include <memory>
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
  // A forward pass over a sparse batch in two parts, for a learner that computes the first
  // layer of a rollout's samples step by step while the server steps and trains on them all
  // at once. Both need a Dense first layer (first_layer_by_columns()), whose output column
  // does not depend on the batch it is computed in. forward_first: the first layer's output
  // for columns [first, first + count) of `x`, keeping nothing. forward_rest: forward(x,
  // mode) given the first layer's output of all of x's columns (forward_first's, put
  // together): the same result, bit for bit, and the same state kept for backward().
  bool first_layer_by_columns() const;
  Matrix forward_first(const SparseBatch& x, int first, int count) const;
  Matrix forward_rest(const SparseBatch& x, const Matrix& first_output, Mode mode);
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
