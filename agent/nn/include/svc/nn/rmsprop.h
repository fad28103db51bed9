// RMSprop as PyTorch implements it (the one Stable-Baselines3's A2C uses):
//   v = alpha * v + (1 - alpha) * g^2;  p -= lr * g / (sqrt(v) + eps),  v starting at 0.
#pragma once

#include <utility>

#include "svc/nn/optimizer.h"

namespace svc::nn {

struct RmsPropOptions {
  double learning_rate = 7e-4;
  double alpha = 0.99;
  double epsilon = 1e-5;
};

class RmsProp : public Optimizer {
 public:
  explicit RmsProp(RmsPropOptions options = {}) : options_(options) {}
  void step(const std::vector<Parameter>& params) override;
  void step_part(const std::vector<Parameter>& params, std::size_t first, std::size_t last,
                 Scalar grad_scale) override;
  void set_learning_rate(double lr) override { options_.learning_rate = lr; }
  std::string_view kind() const override { return "rmsprop"; }
  int averages_per_parameter() const override { return 1; }
  std::vector<Matrix> averages() const override { return v_; }

 protected:
  void set_averages(std::vector<Matrix> averages) override { v_ = std::move(averages); }
  void make_averages(const std::vector<Parameter>& params) override;

 private:
  RmsPropOptions options_;
  std::vector<Matrix> v_;
};

}  // namespace svc::nn
