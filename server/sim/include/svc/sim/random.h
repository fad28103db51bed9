// The simulator's only source of randomness: PCG32 (O'Neill 2014, XSH-RR 64/32), seeded
// through SplitMix64, with our own integer-only sampling. The standard library's
// distributions are implementation-defined, so none are used: a seed gives the same bytes
// on every machine and build.
#pragma once

#include <cmath>
#include <cstdint>

namespace svc::sim {

class Random {
 public:
  explicit Random(std::uint64_t seed = 0) { reseed(seed); }

  void reseed(std::uint64_t seed) {
    std::uint64_t sm = seed;
    state_ = 0;
    inc_ = (splitmix64(sm) << 1u) | 1u;
    next_u32();
    state_ += splitmix64(sm);
    next_u32();
  }

  std::uint32_t next_u32() {
    std::uint64_t old = state_;
    state_ = old * 6364136223846793005ULL + inc_;
    auto xorshifted = static_cast<std::uint32_t>(((old >> 18u) ^ old) >> 27u);
    auto rot = static_cast<std::uint32_t>(old >> 59u);
    return (xorshifted >> rot) | (xorshifted << ((32u - rot) & 31u));
  }

  std::uint64_t next_u64() {
    std::uint64_t hi = next_u32();
    return (hi << 32) | next_u32();
  }

  // Uniform in [0, bound), bound > 0, without modulo bias (Lemire 2019).
  std::uint32_t below(std::uint32_t bound) {
    std::uint64_t m = std::uint64_t{next_u32()} * bound;
    auto low = static_cast<std::uint32_t>(m);
    if (low < bound) {
      std::uint32_t threshold = (0u - bound) % bound;
      while (low < threshold) {
        m = std::uint64_t{next_u32()} * bound;
        low = static_cast<std::uint32_t>(m);
      }
    }
    return static_cast<std::uint32_t>(m >> 32);
  }

  // Uniform in [lo, hi], lo <= hi.
  int between(int lo, int hi) {
    return lo + static_cast<int>(below(static_cast<std::uint32_t>(hi - lo) + 1u));
  }

  // True with probability p32 / 2^32.
  bool chance(std::uint32_t p32) { return next_u32() < p32; }

  // Uniform in [0, 1) with 53 random bits; exact in IEEE doubles on every machine.
  double uniform() { return static_cast<double>(next_u64() >> 11) * 0x1.0p-53; }

 private:
  // The agents' network library has the same function (nn/rng.h); the simulator keeps its own
  // so that it depends on nothing of theirs.
  static std::uint64_t splitmix64(std::uint64_t& x) {
    std::uint64_t z = (x += 0x9E3779B97F4A7C15ULL);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
    return z ^ (z >> 31);
  }

  std::uint64_t state_ = 0;
  std::uint64_t inc_ = 1;
};

// A probability as a 32-bit threshold for Random::chance, clamped to [0, 1].
inline std::uint32_t probability_threshold(double p) {
  if (!(p > 0.0)) return 0;
  if (p >= 1.0) return UINT32_MAX;
  return static_cast<std::uint32_t>(std::floor(p * 4294967296.0));
}

}  // namespace svc::sim
