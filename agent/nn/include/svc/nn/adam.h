// Adam (Kingma & Ba 2015) with bias correction, as Keras and PyTorch implement it.
#pragma once

#include "svc/nn/optimizer.h"

namespace svc::nn {

struct AdamOptions {
  double learning_rate = 1e-3;
  double beta1 = 0.9;
  double beta2 = 0.999;
  double epsilon = 1e-8;
};

class Adam : public Optimizer {
 public:
  explicit Adam(AdamOptions options = {}) : options_(options) {}
  void step(const std::vector<Parameter>& params) override;
  void step_part(const std::vector<Parameter>& params, std::size_t first, std::size_t last,
                 Scalar grad_scale) override;
  void set_learning_rate(double lr) override { options_.learning_rate = lr; }
  std::string_view kind() const override { return "adam"; }
  int averages_per_parameter() const override { return 2; }
  std::vector<Matrix> averages() const override;

 protected:
  void set_averages(std::vector<Matrix> averages) override;
  void make_averages(const std::vector<Parameter>& params) override;

 private:
  struct StepSizes {
    Scalar corrected_lr, corrected_epsilon;
  };
  // Step steps_'s bias-corrected step size and epsilon (steps_ >= 1: after step() or
  // begin_step() counted it).
  StepSizes step_sizes() const;

  AdamOptions options_;
  std::vector<Matrix> m_, v_;
};

}  // namespace svc::nn
