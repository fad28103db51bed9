// An optimiser updates parameters from their gradients. Its per-parameter state is made on
// the first step, in the order of the parameter list, which must stay the same afterwards.
#pragma once

#include <cstdint>
#include <vector>

#include "svc/nn/layer.h"

namespace svc::nn {

class Optimizer {
 public:
  virtual ~Optimizer() = default;
  virtual void step(const std::vector<Parameter>& params) = 0;
  virtual void set_learning_rate(double lr) = 0;
  std::uint64_t steps() const { return steps_; }

 protected:
  std::uint64_t steps_ = 0;
};

}  // namespace svc::nn
