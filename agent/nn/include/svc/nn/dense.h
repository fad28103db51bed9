// Fully connected layer: y = W x + b for every column x of the batch.
#pragma once

#include "svc/nn/init.h"
#include "svc/nn/layer.h"

namespace svc::nn {

class Dense : public Layer {
 public:
  Dense(int inputs, int outputs, Init init, Rng& rng);

  Matrix forward(const Matrix& x, Mode mode) override;
  Matrix backward(const Matrix& grad_out, bool need_input_grad = true) override;
  std::vector<Parameter> parameters() override;
  std::string describe() const override;
  int output_size(int) const override { return static_cast<int>(weight_.rows()); }

  Matrix& weight() { return weight_; }
  Matrix& bias() { return bias_; }

 private:
  Matrix weight_, bias_;  // outputs x inputs, outputs x 1
  Matrix weight_grad_, bias_grad_;
  Matrix input_;
};

}  // namespace svc::nn
