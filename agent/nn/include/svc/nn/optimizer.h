// An optimiser updates parameters from their gradients. Its per-parameter state is made on
// the first step, in the order of the parameter list, which must stay the same afterwards.
#pragma once

#include <cstddef>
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

  // The same step as multiplying every gradient by `grad_scale` (a global-norm clip's factor;
  // 1 leaves them) and then step(), bit for bit, but in one pass over each parameter that
  // also zeroes its gradient for the next backward pass: a third less memory traffic than
  // scaling, stepping and zeroing apart. In parts, so that disjoint parts of the list can be
  // stepped from different threads: begin_step(params) once, then step_part() on ranges
  // [first, last) of the same list that together cover it.
  void begin_step(const std::vector<Parameter>& params);
  virtual void step_part(const std::vector<Parameter>& params, std::size_t first, std::size_t last,
                         Scalar grad_scale) = 0;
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
  // Makes the running averages (zero) for `params` unless they exist: the first step's.
  virtual void make_averages(const std::vector<Parameter>& params) = 0;
  std::uint64_t steps_ = 0;
};

}  // namespace svc::nn
