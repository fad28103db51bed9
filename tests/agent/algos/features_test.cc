// The memory encoding's coarse part, hand-made on a four-level observation: a lone known
// dirt cell far away is a byte of 1 in its 27 x 27 block, an input of 1/255; with
// dirt_presence the same block is also an input of 1, after the coarse planes.
#include "svc/agent/features.h"

#include <catch2/catch.hpp>
#include <map>
#include <vector>

#include "svc/v1/vocabulary.h"

using namespace svc::agent;

namespace {

constexpr int kSide = 11, kCells = kSide * kSide, kLevels = 4;
constexpr int kLevelPlanes = SVC_V1_MEMORY_LEVEL_PLANES;

FeatureSpec four_levels(bool presence) {
  FeatureSpec spec;
  spec.encoding = Encoding::kMemory;
  spec.frames = spec.frames_used = 1;
  spec.frame_cells = kCells;
  spec.side = kSide;
  spec.levels = kLevels;
  spec.dirt_presence = presence;
  return spec;
}

// Everything clean around the robot, nothing else known but one dirt cell in the block
// `cell` of the coarsest level (and so in its blocks of levels 1 and 2 as well).
std::vector<std::uint8_t> lone_dirt(int cell) {
  std::vector<std::uint8_t> obs((kLevelPlanes * kLevels + SVC_V1_MEMORY_SUMMARY_PLANES) * kCells,
                                0);
  for (int i = 0; i < kCells; ++i) obs[svc::v1::MEMORY_KIND_CLEAN * kCells + i] = 255;
  const int bytes[] = {0, 29, 4, 1};  // ceil(255 / s^2) for the scales 1, 3, 9, 27
  for (int level = 1; level < kLevels; ++level)
    obs[(kLevelPlanes * level + svc::v1::MEMORY_KIND_DIRT) * kCells + cell] =
        static_cast<std::uint8_t>(bytes[level]);
  obs[kLevelPlanes * kLevels * kCells] = 1;  // reachable known dirt
  return obs;
}

std::map<int, float> entries(const std::vector<std::uint8_t>& obs, const FeatureSpec& spec) {
  svc::nn::SparseBatch batch(spec.inputs());
  append_sparse_features(obs, spec, batch);
  std::map<int, float> out;
  for (int k = batch.begin(0); k < batch.end(0); ++k) out[batch.indices()[k]] = batch.values()[k];
  return out;
}

}  // namespace

TEST_CASE("With dirt_presence a block's known dirt is also a 1, however few cells it holds") {
  const FeatureSpec plain = four_levels(false), presence = four_levels(true);
  REQUIRE(presence.split() == plain.split());
  REQUIRE(presence.inputs() == plain.inputs() + (kLevels - 1) * kCells);

  const int cell = 3;
  const auto obs = lone_dirt(cell);
  const auto without = entries(obs, plain), with = entries(obs, presence);
  // The same inputs up to the coarse planes' end, then one presence input per level.
  for (const auto& [index, value] : without) CHECK(with.at(index) == value);
  REQUIRE(with.size() == without.size() + kLevels - 1);
  // The coarsest level's DIRT density (the coarse planes: UNKNOWN, WALL, DIRT per level 1..).
  const int coarse_dirt_3 = plain.split() + (3 * (kLevels - 2) + 2) * kCells + cell;
  CHECK(without.at(coarse_dirt_3) == Approx(1.0 / 255));
  for (int level = 1; level < kLevels; ++level)
    CHECK(with.at(plain.inputs() + (level - 1) * kCells + cell) == 1.0f);
}
