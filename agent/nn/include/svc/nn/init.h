// Seeded weight initialisation. Glorot suits sigmoid/softmax/linear layers, He the layers
// followed by ReLU (it keeps the activations' variance from shrinking layer after layer).
#pragma once

#include <string_view>

#include "svc/nn/rng.h"
#include "svc/nn/scalar.h"

namespace svc::nn {

enum class Init {
  kGlorotUniform,  // U(-l, l), l = sqrt(6 / (fan_in + fan_out))
  kHeNormal,       // N(0, 2 / fan_in)
  kZero,
};

// Fills `w` (fan_out x fan_in) by `init`, drawing from `rng`.
void initialize(Matrix& w, Init init, Rng& rng);
std::string_view to_string(Init init);

}  // namespace svc::nn
