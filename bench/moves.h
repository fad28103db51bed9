#pragma once
// The benchmarks' moves, from one linear congruential generator: every benchmark that steps a
// server (and client_bench.py's moves(), which makes the same numbers) asks it for the same
// work. Other moves are other work: with a few vectors repeated, each copy drifts its own way
// into walls, and under the world's default a wall ends the episode. Moves only: STOP would end
// most episodes at once and measure resets instead of steps.

#include <cstdint>
#include <vector>

namespace svc::bench {

// One move for each of `copies` copies; `state` goes on to the next call's.
inline std::vector<std::uint8_t> random_moves(int copies, std::uint32_t& state) {
  std::vector<std::uint8_t> moves(static_cast<std::size_t>(copies));
  for (auto& m : moves) m = std::uint8_t(((state = state * 1664525u + 1013904223u) >> 16) % 4);
  return moves;
}

// `count` move vectors, for a loop that steps with them in turn; `state` goes on to the next
// call's.
inline std::vector<std::vector<std::uint8_t>> move_cycle(int copies, std::uint32_t& state,
                                                         int count) {
  std::vector<std::vector<std::uint8_t>> cycle;
  for (int k = 0; k < count; ++k) cycle.push_back(random_moves(copies, state));
  return cycle;
}

// The same from `seed`.
inline std::vector<std::vector<std::uint8_t>> move_cycle(int copies, std::uint32_t seed = 1) {
  return move_cycle(copies, seed, 8);
}

}  // namespace svc::bench
