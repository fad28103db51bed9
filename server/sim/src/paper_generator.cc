// The paper's map: each interior cell draws z ~ N(0, 1) and thresholds it. Thresholding a
// normal draw is the same as thresholding a uniform one at Phi(threshold), so each cell takes
// one 32-bit uniform draw compared with integer thresholds: exact, fast, and the same on
// every machine (no floating point touches the cells). The cell numbers are Cell's:
// WALL 0, HEAVY_DIRT 1, DIRT 2, CLEAN 3.
#include <cmath>
#include <cstdint>

#include "svc/sim/map.h"

namespace svc::sim {
namespace {

// P(z < x) for z ~ N(0, 1), scaled to 2^32.
std::uint64_t normal_cdf_threshold(double x) {
  const double p = 0.5 * std::erfc(-x / std::sqrt(2.0));
  if (p <= 0.0) return 0;
  if (p >= 1.0) return std::uint64_t{1} << 32;
  return static_cast<std::uint64_t>(std::llround(p * 4294967296.0));
}

}  // namespace

Map generate_paper(const Config& config, Random& rng) {
  const std::uint64_t wall_below = normal_cdf_threshold(config.paper_wall_below);
  const std::uint64_t clean_above = normal_cdf_threshold(config.paper_clean_above);
  const std::uint64_t heavy_above = normal_cdf_threshold(config.paper_heavy_above);
  Map map(config.height, config.width, Cell::kWall);
  for (int r = 1; r + 1 < map.height; ++r) {
    Cell* row = &map.cells[std::size_t(r) * map.width];
    for (int c = 1; c + 1 < map.width; ++c) {
      const std::uint64_t u = rng.next_u32();
      // Branch-free: the four outcomes are random, so branches would mispredict half the time.
      const int clean_or_heavy = u >= clean_above;
      const int heavy = u >= heavy_above;
      const int wall = u < wall_below;
      const int kind = (2 + clean_or_heavy - 2 * heavy) & -(1 - wall);
      row[c] = static_cast<Cell>(kind);
    }
  }
  return map;
}

}  // namespace svc::sim
