// Helpers of the greedy planner's tests: run an episode in-process, and the facts about a
// world the planner is judged against (what dirt is reachable, the optimal number of moves).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "svc/planner/greedy_planner.h"
#include "svc/sim/env.h"

namespace svc::planner::testing {

struct EpisodeResult {
  svc::sim::EpisodeStats stats;
  bool stopped = false;    // the episode ended by the planner's STOP
  bool truncated = false;  // max_steps reached first
  int last_action = -1;
  // Moves until the last reachable dirt cell was cleaned (the part an optimal cleaner with
  // the whole map in hand is compared on); -1 if it never was.
  int moves_to_clean_all = -1;
  bool dead_reckoning_ok = true;  // the planner's position always matched the world's
};

// Runs one episode (env.reset() must have been called) with a freshly reset planner.
EpisodeResult run_episode(svc::sim::Env& env, GreedyPlanner& planner, int reachable_dirt);

// The dirt cells reachable from the robot without entering a wall or heavy dirt.
int count_reachable_dirt(const svc::sim::World& world);

// The fewest moves that clean every reachable dirt cell, by breadth-first search over
// (robot cell, set of dirt cells cleaned); -1 if there are more than `max_dirt` of them.
int optimal_moves(const svc::sim::World& world, int max_dirt = 12);

// A configuration for a text map in the file generator.
svc::sim::Config text_map_config(const std::string& text,
                                 svc::sim::Collision collision = svc::sim::Collision::kTerminate);

// A random text map, h x w with a wall border: about wall_p walls, heavy_p heavy dirt, and
// exactly `dirt` dirt cells where there is room; deterministic in the seed.
std::string random_text_map(int h, int w, int dirt, double wall_p, double heavy_p,
                            std::uint64_t seed);

}  // namespace svc::planner::testing
