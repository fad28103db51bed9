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
