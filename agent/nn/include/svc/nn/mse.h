// Mean squared error over every element (Keras' "mse" on a batch): the loss and its
// gradient with respect to the prediction.
#pragma once

#include "svc/nn/scalar.h"

namespace svc::nn {

struct LossResult {
  double loss = 0.0;
  Matrix grad;  // d loss / d input, same shape as the input
};

LossResult mse(const Matrix& prediction, const Matrix& target);

}  // namespace svc::nn
