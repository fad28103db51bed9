#include "svc/nn/product_blocking.h"

#include <Eigen/Core>

namespace svc::nn {

void use_fixed_product_blocking() {
  static const bool done = [] {
    Eigen::setCpuCacheSizes(32 * 1024, 1024 * 1024, 32 * 1024 * 1024);
    return true;
  }();
  (void)done;
}

}  // namespace svc::nn
