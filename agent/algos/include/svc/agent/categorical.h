// Sampling an action from a probability vector with the network library's seeded Rng, so a
// seed gives the same actions on every machine.
#pragma once

#include <cstdint>

#include "svc/nn/rng.h"
#include "svc/nn/scalar.h"

namespace svc::agent {

// `probabilities` is one column; returns an index in [0, rows).
std::uint8_t sample_categorical(const nn::Matrix& probabilities, Eigen::Index column, nn::Rng& rng);

// The most likely action of the column (the lowest index among ties).
std::uint8_t argmax_categorical(const nn::Matrix& probabilities, Eigen::Index column);

// A sample from the column, or its argmax when `deterministic` (evaluation's --deterministic).
std::uint8_t choose_action(const nn::Matrix& probabilities, Eigen::Index column, nn::Rng& rng,
                           bool deterministic);

}  // namespace svc::agent
