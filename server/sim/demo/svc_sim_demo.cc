// Plays one seeded random episode in-process and writes the Figure 3 picture of its last
// step: the quickest look at the world without a server.
#include <CLI/CLI.hpp>
#include <cstdio>
#include <fstream>

#include "svc/sim/env.h"
#include "svc/sim/error.h"
#include "svc/sim/random.h"
#include "svc/sim/render.h"

int main(int argc, char** argv) {
  CLI::App app{"Render a seeded map after a short random episode"};
  svc::sim::Config config;
  std::uint64_t seed = 1;
  int steps = 200;
  std::string out = "episode.png";
  std::string generator = "paper", collision = "bump", observation = "gray";
  app.add_option("--seed", seed, "map and policy seed");
  app.add_option("--steps", steps, "steps of the random walk")->check(CLI::PositiveNumber);
  app.add_option("--height", config.height, "cells");
  app.add_option("--width", config.width, "cells");
  app.add_option("--generator", generator, "paper, rooms or file");
  app.add_option("--map", config.map_path, "map file for --generator file");
  app.add_option("--collision", collision, "terminate or bump");
  app.add_option("--cell-px", config.cell_px, "pixels per cell");
  app.add_option("--observation", observation,
                 "gray, rgb, cells or memory (memory adds the "
                 "explored map to the picture)");
  app.add_option("--out", out, "PNG to write");
  CLI11_PARSE(app, argc, argv);
  try {
    config.set("generator", generator);
    config.set("collision", collision);
    config.set("observation", observation);
    config.max_steps = steps;
    svc::sim::Env env(config, seed);
    env.reset();
    svc::sim::Random policy(seed);
    for (;;) {
      const auto step = env.step(static_cast<int>(policy.below(4)));
      if (step.terminated || step.truncated) break;
    }
    std::ofstream(out, std::ios::binary)
        << svc::sim::encode_png(svc::sim::render(env.config(), env.world(), env.explored()));
    const auto& s = env.stats();
    std::printf(
        "%s map %dx%d seed %llu -> %s\n"
        "episode: steps %u, cleaned %u of %u (dirt_cleaned %.3f), efficiency %.3f, "
        "wasted_moves %u, heavy_entries %u, collisions %u, coverage %.3f, return %.1f\n",
        generator.c_str(), env.config().height, env.config().width,
        static_cast<unsigned long long>(seed), out.c_str(), s.steps, s.cleaned, s.initial_dirt,
        s.dirt_cleaned(), s.efficiency(), s.wasted_moves, s.heavy_entries, s.collisions,
        s.coverage(), s.episode_return);
  } catch (const svc::sim::Error& e) {
    std::fprintf(stderr, "svc-sim-demo: %s\n", e.what());
    return 2;
  }
  return 0;
}
