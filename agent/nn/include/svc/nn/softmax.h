// Softmax over each column: a probability vector per batch element.
#pragma once

#include "svc/nn/layer.h"

namespace svc::nn {

class Softmax : public Layer {
 public:
  Matrix forward(const Matrix& x, Mode mode) override;
  Matrix backward(const Matrix& grad_out, bool need_input_grad = true) override;
  std::string describe() const override { return "softmax"; }

 private:
  Matrix output_;
};

// The column-wise softmax on its own, for heads that keep logits (numerically stable).
Matrix softmax_columns(const Matrix& logits);
// log softmax_columns(logits), computed as z - max - log(sum(exp(z - max))) so that it stays
// finite where a probability underflows to 0 (the policy-gradient losses take its logs).
Matrix log_softmax_columns(const Matrix& logits);

}  // namespace svc::nn
