// The seed of the episodes a run starts when it cannot go on with the ones it had: after
// `--resume`, or after the server was lost and its handles were made again. The server cannot
// put a copy back where its stream was, so the run takes new maps; they come from a 64-bit
// mix of the run's seed and how far it had come, which neither repeats the maps of the run's
// start (seed + i) nor meets the held-out maps an evaluation uses (a seed + a small offset)
// except by a 1-in-2^64 chance.
#pragma once

#include <cstdint>

#include "svc/nn/rng.h"

namespace svc::agent {

inline std::uint64_t continuation_seed(std::uint64_t seed, std::uint64_t steps) {
  // SplitMix64, twice: neighbouring (seed, steps) pairs land far apart.
  std::uint64_t mixed = nn::splitmix64(seed) ^ steps;
  return nn::splitmix64(mixed);
}

}  // namespace svc::agent
