// The network library's randomness: xoshiro256** (Blackman & Vigna 2018) seeded through
// SplitMix64, with our own sampling. std:: distributions differ between standard libraries,
// so a seed would not give the same weights, dropout masks and actions everywhere.
#pragma once

#include <array>
#include <cstdint>

namespace svc::nn {

// SplitMix64 (Steele, Lea & Flood 2014): advances `state` and returns a well-mixed word;
// what seeds Rng, and a mix for any seed derived from others.
inline std::uint64_t splitmix64(std::uint64_t& state) {
  std::uint64_t z = (state += 0x9E3779B97F4A7C15ULL);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
  return z ^ (z >> 31);
}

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

  // Everything the stream depends on, for checkpoints: a generator given another's state
  // draws exactly what that one would have drawn next.
  struct State {
    std::array<std::uint64_t, 4> words{};
    bool has_spare = false;
    double spare = 0.0;
  };
  State state() const { return {{s_[0], s_[1], s_[2], s_[3]}, has_spare_, spare_}; }
  void set_state(const State& state);

 private:
  std::uint64_t s_[4] = {};
  double spare_ = 0.0;
  bool has_spare_ = false;
};

}  // namespace svc::nn
