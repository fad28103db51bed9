// Two fully connected layers side by side on two parts of one input: inputs [0, split) feed
// `a`, inputs [split, end) feed `b`, and the output is a's above b's. A wide layer for a rich
// sparse part (the sensor window's one-hot cells) beside a narrow one for a dense part (the
// pooled map around it) costs a fraction of one wide layer over both.
#pragma once

#include "svc/nn/dense.h"

namespace svc::nn {

class SplitDense : public Layer {
 public:
  SplitDense(int inputs_a, int outputs_a, int inputs_b, int outputs_b, Init init, Rng& rng);

  Matrix forward(const Matrix& x, Mode mode) override;
  Matrix forward(const SparseBatch& x, Mode mode) override;
  // No input gradient (as Dense on a sparse input): a split layer is a first layer.
  Matrix backward(const Matrix& grad_out, bool need_input_grad = true) override;
  std::vector<Parameter> parameters() override;
  std::string describe() const override;
  int output_size(int) const override { return outputs_a_ + outputs_b_; }

  int split() const { return inputs_a_; }

 private:
  int inputs_a_, outputs_a_, outputs_b_;
  Dense a_, b_;
  SparseBatch part_a_, part_b_;
};

}  // namespace svc::nn
