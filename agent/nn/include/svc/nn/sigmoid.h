// 1 / (1 + e^-x), element-wise.
#pragma once

#include "svc/nn/layer.h"

namespace svc::nn {

class Sigmoid : public Layer {
 public:
  Matrix forward(const Matrix& x, Mode mode) override;
  Matrix backward(const Matrix& grad_out, bool need_input_grad = true) override;
  std::string describe() const override { return "sigmoid"; }

 private:
  Matrix output_;
};

}  // namespace svc::nn
