// max(0, x), element-wise.
#pragma once

#include "svc/nn/layer.h"
#include "svc/nn/saved_batch.h"

namespace svc::nn {

class ReLU : public Layer {
 public:
  Matrix forward(const Matrix& x, Mode mode) override;
  Matrix backward(const Matrix& grad_out, bool need_input_grad = true) override;
  bool column_wise(int) const override { return true; }  // element by element
  void keep_for_backward(const Matrix& x, Mode mode) override;
  std::string describe() const override { return "relu"; }

 private:
  SavedBatch input_;
};

}  // namespace svc::nn
