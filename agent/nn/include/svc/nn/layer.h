// A layer of a feed-forward network: forward() on a batch (columns) keeps what backward()
// needs; backward() adds the parameter gradients and returns the gradient of the input.
#pragma once

#include <string>
#include <vector>

#include "svc/nn/scalar.h"
#include "svc/nn/sparse.h"

namespace svc::nn {

// Dropout is the only layer that behaves differently: active in training, identity in eval.
// kInference is eval that keeps nothing for a backward pass (acting, bootstrap values): no
// copy of each layer's input per call.
enum class Mode { kTrain, kEval, kInference };

// A learned tensor and its gradient, both owned by the layer.
struct Parameter {
  std::string name;
  Matrix* value;
  Matrix* grad;
};

class Layer {
 public:
  virtual ~Layer() = default;
  virtual Matrix forward(const Matrix& x, Mode mode) = 0;
  // The same for a sparse batch; only a first layer with weights (Dense) takes one.
  virtual Matrix forward(const SparseBatch& x, Mode mode);
  // `need_input_grad` false lets the first layer skip the largest product of a backward pass.
  virtual Matrix backward(const Matrix& grad_out, bool need_input_grad = true) = 0;
  virtual std::vector<Parameter> parameters() { return {}; }
  // Whether the output for a column of a batch of `columns` has the same bits in any larger
  // batch it is a part of (its columns starting at a multiple of 4), so that a learner may
  // compute a rollout's outputs step by step and train on them as one pass (Sequential::
  // forward_rest). False unless a layer says so (Dense on dense input, ReLU).
  virtual bool column_wise(int /*columns*/) const { return false; }
  // What forward(x, mode) keeps for backward(), without computing the output: for a
  // column_wise() layer whose outputs a learner gathered. Others: std::logic_error.
  virtual void keep_for_backward(const Matrix& x, Mode mode);
  // Part of the architecture description a checkpoint must match, e.g. "dense(484,512)".
  virtual std::string describe() const = 0;
  virtual int output_size(int input_size) const { return input_size; }
};

}  // namespace svc::nn
