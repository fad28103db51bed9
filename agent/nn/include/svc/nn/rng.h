// The network library's randomness: xoshiro256** (Blackman & Vigna 2018) seeded through
// SplitMix64, with our own sampling. std:: distributions differ between standard libraries,
// so a seed would not give the same weights, dropout masks and actions everywhere.
#pragma once

#include <cstdint>

namespace svc::nn {

class Rng {
 public:
  explicit Rng(std::uint64_t seed = 0) { reseed(seed); }

  void reseed(std::uint64_t seed);
  std::uint64_t next_u64();
  // Uniform in [0, 1) with 53 random bits.
  double uniform() { return static_cast<double>(next_u64() >> 11) * 0x1.0p-53; }
  // Uniform in [0, bound), bound > 0, without modulo bias (Lemire 2019).
  std::uint32_t below(std::uint32_t bound);
  // Standard normal by Box-Muller on our own uniforms.
  double normal();

 private:
  std::uint64_t s_[4] = {};
  double spare_ = 0.0;
  bool has_spare_ = false;
};

}  // namespace svc::nn
