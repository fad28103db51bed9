// Inverted dropout: in training each element is zeroed with probability `rate` and the rest
// scaled by 1 / (1 - rate), so evaluation is the identity and needs no rescaling.
#pragma once

#include <cstdint>

#include "svc/nn/layer.h"
#include "svc/nn/rng.h"

namespace svc::nn {

class Dropout : public Layer {
 public:
  Dropout(double rate, std::uint64_t seed);

  Matrix forward(const Matrix& x, Mode mode) override;
  Matrix backward(const Matrix& grad_out, bool need_input_grad = true) override;
  std::string describe() const override;

  // Restarts the mask stream: two forwards after the same reseed draw the same mask, which
  // is what a finite-difference check of a training-mode network needs.
  void reseed(std::uint64_t seed) { rng_.reseed(seed); }
  double rate() const { return rate_; }
  // The mask stream itself, which a checkpoint keeps so a resumed run draws the same masks.
  Rng& rng() { return rng_; }

 private:
  double rate_;
  Rng rng_;
  Matrix mask_;  // 0 or 1/(1-rate); empty after an eval-mode forward
};

}  // namespace svc::nn
