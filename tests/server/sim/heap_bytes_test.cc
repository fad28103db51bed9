// A vector env's heap_bytes() is what the allocator gave it: the account a server charges a
// make against its memory limit, so an account that forgot a buffer would let a client take
// the machine's memory while the server believed it had room.
#include <catch2/catch.hpp>
#include <cstdint>
#include <string>
#include <vector>

#include "svc/sim/vector_env.h"

#if defined(__SANITIZE_ADDRESS__)
// libasan's own account (GCC ships no header for it; clang's sanitizer/allocator_interface.h
// declares the same function).
extern "C" std::size_t __sanitizer_get_current_allocated_bytes();
#else
#include <malloc.h>
#endif

using namespace svc::sim;

namespace {

// Bytes the allocator has handed out and not taken back.
std::size_t allocated_bytes() {
#if defined(__SANITIZE_ADDRESS__)
  return __sanitizer_get_current_allocated_bytes();
#else
  const struct mallinfo2 m = mallinfo2();
  return m.uordblks + m.hblkhd;
#endif
}

struct Case {
  std::string name;
  int side, view_radius, frames;
  bool memory;
  int levels;
  bool compass;
  int copies;
  std::string map_data = {};  // a file map, or the paper's generator
};

// A 64 x 64 room, walls around: a file map's text.
std::string room_map() {
  std::string text;
  for (int r = 0; r < 64; ++r) {
    for (int c = 0; c < 64; ++c) text += r == 0 || c == 0 || r == 63 || c == 63 ? '#' : '.';
    text += '\n';
  }
  return text;
}

}  // namespace

TEST_CASE("A vector env's heap_bytes() is what the allocator gave it, as its episodes run") {
  const std::vector<Case> cases = {
      {"the defaults", 100, 5, 4, false, 4, false, 32},
      {"memory, four levels", 100, 5, 4, true, 4, false, 16},
      {"memory, four levels and the compass", 100, 5, 4, true, 4, true, 16},
      {"8 x 8 seen from radius 32, 16 frames", 8, 32, 16, false, 4, false, 32},
      {"8 x 8 seen from radius 32, five levels and the compass", 8, 32, 4, true, 5, true, 16},
      {"512 x 512", 512, 5, 4, false, 4, false, 2},
      {"a file map (each copy keeps the configuration's map bytes)", 64, 5, 4, false, 4, false, 32,
       room_map()},
  };
  for (const Case& c : cases) {
    SECTION(c.name) {
      Config config;
      config.height = config.width = c.side;
      config.view_radius = c.view_radius;
      config.frames = c.frames;
      if (!c.map_data.empty()) {
        config.generator = Generator::kFile;
        config.map_data = c.map_data;
      }
      config.max_steps = 300;  // some copies start a second episode within the steps below
      if (c.memory) {
        config.observation = ObservationMode::kMemory;
        config.memory_levels = c.levels;
        config.memory_compass = c.compass ? 1 : 0;
      }
      const std::size_t before = allocated_bytes();
      std::size_t at_reset = 0, after_steps = 0, allocated = 0;
      {
        VectorEnv env(config, c.copies, 7, Autoreset::kSameStep);
        env.reset();
        at_reset = env.heap_bytes();
        std::vector<std::uint8_t> actions(static_cast<std::size_t>(c.copies));
        for (int s = 0; s < 500; ++s) {
          // Runs of a few steps in one direction: the robots explore rather than dither.
          for (int i = 0; i < c.copies; ++i)
            actions[static_cast<std::size_t>(i)] = static_cast<std::uint8_t>((s / 7 + i) % 4);
          env.step(actions);
        }
        after_steps = env.heap_bytes();
        allocated = allocated_bytes() - before;
      }
      INFO("allocated " << allocated << " bytes, heap_bytes() " << after_steps << " (at reset "
                        << at_reset << ")");
      // The allocator's own bookkeeping and the vectors of pointers' few bytes apart, the
      // same: within 2 %.
      CHECK(double(after_steps) >= 0.98 * double(allocated));
      CHECK(double(after_steps) <= 1.02 * double(allocated));
      // What make() charges on top of the reset copy covers the growth of these episodes.
      CHECK(after_steps <= at_reset / 2 * 3);
    }
  }
}
