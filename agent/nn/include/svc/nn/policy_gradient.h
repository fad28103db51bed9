// The policy-gradient loss of REINFORCE and A2C on logits (one column per sample):
//   L = mean_i [ -log pi(a_i | s_i) * A_i ] - entropy_coef * mean_i H(pi(. | s_i))
// Working on logits with log-softmax keeps log pi finite when a probability underflows.
#pragma once

#include <cstdint>
#include <span>

#include "svc/nn/mse.h"

namespace svc::nn {

struct PolicyGradientResult {
  double loss = 0.0;
  double entropy = 0.0;  // mean entropy of the batch's distributions, for the log
  Matrix grad;           // d L / d logits
};

PolicyGradientResult policy_gradient(const Matrix& logits, std::span<const std::uint8_t> actions,
                                     std::span<const Scalar> advantages, double entropy_coef);

}  // namespace svc::nn
