#include "svc/nn/layer.h"

#include <stdexcept>

namespace svc::nn {

Matrix Layer::forward(const SparseBatch&, Mode) {
  throw std::invalid_argument(describe() + " takes dense input only");
}

void Layer::keep_for_backward(const Matrix&, Mode) {
  throw std::logic_error(describe() + " computes its output in the pass that keeps its input");
}

}  // namespace svc::nn
