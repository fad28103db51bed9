#include "svc/nn/layer.h"

#include <stdexcept>

namespace svc::nn {

Matrix Layer::forward(const SparseBatch&, Mode) {
  throw std::invalid_argument(describe() + " takes dense input only");
}

}  // namespace svc::nn
