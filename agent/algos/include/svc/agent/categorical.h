// Sampling an action from a probability vector with the network library's seeded Rng, so a
// seed gives the same actions on every machine.
#pragma once

#include <cstdint>

#include "svc/nn/rng.h"
#include "svc/nn/scalar.h"

namespace svc::agent {

// `probabilities` is one column; returns an index in [0, rows).
std::uint8_t sample_categorical(const nn::Matrix& probabilities, Eigen::Index column, nn::Rng& rng);

}  // namespace svc::agent
