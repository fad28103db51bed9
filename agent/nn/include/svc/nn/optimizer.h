// An optimiser updates parameters from their gradients. Its per-parameter state is made on
// the first step, in the order of the parameter list, which must stay the same afterwards.
#pragma once

#include <cstdint>
#include <string_view>
#include <vector>

#include "svc/nn/layer.h"

namespace svc::nn {

class Optimizer {
 public:
  virtual ~Optimizer() = default;
  virtual void step(const std::vector<Parameter>& params) = 0;
  virtual void set_learning_rate(double lr) = 0;
  std::uint64_t steps() const { return steps_; }

  // The state a checkpoint keeps, so that a restored optimiser takes exactly the step the
  // original would have: the step count and the running averages, averages_per_parameter()
  // tensors for each parameter of the list it steps, grouped by kind (Adam: every first
  // moment, then every second moment). None before the first step.
  virtual std::string_view kind() const = 0;
  virtual int averages_per_parameter() const = 0;
  virtual std::vector<Matrix> averages() const = 0;
  // Replaces the state. Throws std::invalid_argument unless `averages` is empty or a
  // multiple of averages_per_parameter(); that they fit the parameters is the caller's check.
  void restore(std::uint64_t steps, std::vector<Matrix> averages);

 protected:
  virtual void set_averages(std::vector<Matrix> averages) = 0;
  std::uint64_t steps_ = 0;
};

}  // namespace svc::nn
