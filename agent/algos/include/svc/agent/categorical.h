// Sampling an action from a probability vector with the network library's seeded Rng, so a
// seed gives the same actions on every machine.
#pragma once

#include <cstdint>

#include "svc/agent/agent.h"
#include "svc/nn/rng.h"
#include "svc/nn/scalar.h"

namespace svc::agent {

// `probabilities` is one column; returns an index in [0, rows).
std::uint8_t sample_categorical(const nn::Matrix& probabilities, Eigen::Index column, nn::Rng& rng);

// The most likely action of the column (the lowest index among ties).
std::uint8_t argmax_categorical(const nn::Matrix& probabilities, Eigen::Index column);

// A sample of p^(1/temperature) renormalised, which draws one number from `rng` as
// sample_categorical does (at temperature 1 the same action); temperature > 0.
std::uint8_t sample_categorical_at(const nn::Matrix& probabilities, Eigen::Index column,
                                   double temperature, nn::Rng& rng);

// The action `choice` asks for from the column: its argmax, or a sample at its temperature.
std::uint8_t choose_action(const nn::Matrix& probabilities, Eigen::Index column, nn::Rng& rng,
                           const ActionChoice& choice);

}  // namespace svc::agent
