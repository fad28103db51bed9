// Golden determinism: the hashes of a few seeded maps and of a seeded episode are pinned,
// so any change to the generators, the PRNG, the rules or the sensor shows up here. A seed
// must give these bytes on every machine and build; if you change the world on purpose,
// update the pins in the same commit and say so.
#include <catch2/catch.hpp>
#include <cstring>

#include "svc/sim/env.h"
#include "svc/sim/map.h"

using namespace svc::sim;

namespace {

// FNV-1a, 64 bit: simple enough to re-implement anywhere to check our bytes.
struct Fnv1a {
  std::uint64_t h = 0xcbf29ce484222325ULL;
  void add(const void* data, std::size_t n) {
    const auto* p = static_cast<const std::uint8_t*>(data);
    for (std::size_t i = 0; i < n; ++i) h = (h ^ p[i]) * 0x100000001b3ULL;
  }
};

std::uint64_t map_hash(Generator g, std::uint64_t seed) {
  Config config;
  config.generator = g;
  Random rng(seed);
  const Map map = generate_map(config, rng);
  Fnv1a f;
  f.add(map.cells.data(), map.cells.size());
  return f.h;
}

std::uint64_t episode_hash(Generator g, std::uint64_t seed) {
  Config config;
  config.generator = g;
  config.height = 40;
  config.width = 30;
  config.max_steps = 600;
  Env env(config, seed);
  env.reset();
  Random policy(seed + 1);
  Fnv1a f;
  f.add(env.observation().data(), env.observation_size());
  for (int episode = 0; episode < 3; ++episode) {
    for (;;) {
      const StepOutcome out = env.step(static_cast<int>(policy.below(5)));
      const float reward = static_cast<float>(out.reward);
      const std::uint8_t flags = std::uint8_t(out.terminated) | std::uint8_t(out.truncated) << 1;
      f.add(env.observation().data(), env.observation_size());
      f.add(&reward, sizeof reward);
      f.add(&flags, 1);
      if (out.terminated || out.truncated) break;
    }
    const EpisodeStats s = env.stats();
    const std::uint32_t counts[] = {s.cleaned,    s.dirt_left,    s.initial_dirt,
                                    s.steps,      s.wasted_moves, s.heavy_entries,
                                    s.collisions, s.visited_cells};
    f.add(counts, sizeof counts);
    env.reset();
  }
  return f.h;
}

}  // namespace

TEST_CASE("the PRNG's stream is pinned", "[determinism]") {
  Random rng(0);
  const std::uint32_t first[] = {rng.next_u32(), rng.next_u32(), rng.next_u32()};
  Random again(0);
  for (std::uint32_t v : first) CHECK(again.next_u32() == v);
  Fnv1a f;
  Random stream(12345);
  for (int i = 0; i < 1000; ++i) {
    const std::uint32_t v = stream.next_u32();
    f.add(&v, sizeof v);
  }
  CHECK(f.h == 0x09e3128d4d9cdbf8ULL);
}

TEST_CASE("seeded maps have pinned bytes", "[determinism]") {
  CHECK(map_hash(Generator::kPaper, 1) == 0x82141df6b505df97ULL);
  CHECK(map_hash(Generator::kPaper, 2) == 0x1a30a20c4f0cc3a8ULL);
  CHECK(map_hash(Generator::kRooms, 1) == 0x6ad5ca3f40b6e029ULL);
  CHECK(map_hash(Generator::kRooms, 2) == 0x3e0b17e50d18da4aULL);
}

TEST_CASE("a seeded episode has pinned observations and rewards", "[determinism]") {
  CHECK(episode_hash(Generator::kPaper, 7) == 0xb56d138936a56defULL);
  CHECK(episode_hash(Generator::kRooms, 7) == 0xdf32561b2b5478b3ULL);
}

TEST_CASE("reset with a seed replays the episode exactly", "[determinism]") {
  Config config;
  config.collision = Collision::kBump;
  Env a(config, 1), b(config, 999);
  a.reset(77);
  b.reset();
  b.reset(77);
  Random pa(3), pb(3);
  for (int i = 0; i < 500; ++i) {
    const auto oa = a.step(static_cast<int>(pa.below(4)));
    const auto ob = b.step(static_cast<int>(pb.below(4)));
    REQUIRE(oa.reward == ob.reward);
    REQUIRE(std::memcmp(a.observation().data(), b.observation().data(), a.observation_size()) == 0);
  }
  CHECK(a.stats() == b.stats());
}
