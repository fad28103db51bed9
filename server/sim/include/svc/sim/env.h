// One environment: a configuration, its random stream, and the episode in progress, with
// the Gymnasium contract: reset() starts an episode, step() advances it.
#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <span>
#include <vector>

#include "svc/sim/action.h"
#include "svc/sim/config.h"
#include "svc/sim/map.h"
#include "svc/sim/memory_observation.h"
#include "svc/sim/random.h"
#include "svc/sim/sensor.h"
#include "svc/sim/world.h"

namespace svc::sim {

class Env {
 public:
  // Validates `config` (ConfigError) and loads a file map once (MapError). `obs_storage`,
  // when given, is where the observation lives (observation_size() bytes), so a VectorEnv
  // can keep all of its copies' observations in one buffer; otherwise the Env owns it.
  // `file_map` lets copies share one parsed file map. No episode runs until reset().
  explicit Env(Config config, std::uint64_t seed = 0, std::uint8_t* obs_storage = nullptr,
               std::shared_ptr<const Map> file_map = nullptr);
  Env(const Env&) = delete;
  Env& operator=(const Env&) = delete;

  // Starts an episode on a new map. With a seed, the random stream restarts from it first
  // (Gymnasium's reset(seed=...)): the same seed gives the same episode.
  void reset(std::optional<std::uint64_t> seed = std::nullopt);
  // The map the next reset would play is drawn from the stream; this is the one in play.
  const Map& map() const { return map_; }

  // Advances the episode. Throws Error(kInvalidArgument) for an action outside 0..4 and
  // Error(kFailedPrecondition) before the first reset or once the episode has ended.
  StepOutcome step(int action);
  // Hints that step(action) comes soon, in three stages some copies apart, for a VectorEnv
  // stepping many copies in turn: each stage reads only what the one before brought in (this
  // Env's pointer to its world, then the World, then the cells the move reads; World::prefetch).
  // They change nothing, and ignore what step() would refuse.
  void prefetch_env() const { __builtin_prefetch(&world_); }
  void prefetch_world() const {
    const char* w = reinterpret_cast<const char*>(world_.get());
    if (!w) return;
    for (std::size_t line = 0; line < sizeof(World); line += 64) __builtin_prefetch(w + line);
  }
  void prefetch(int action) const {
    if (world_ && action >= 0 && action < kNumActions)
      world_->prefetch(static_cast<Action>(action));
  }

  const Config& config() const { return config_; }
  bool started() const { return world_ != nullptr; }
  const World& world() const;  // Error(kFailedPrecondition) before the first reset
  const EpisodeStats& stats() const { return world_ ? world_->stats() : no_stats_; }
  bool ended() const { return world_ && world_->ended(); }
  const std::shared_ptr<const Map>& file_map() const { return file_map_; }
  std::span<const std::uint8_t> observation() const { return {obs_, obs_size_}; }
  std::size_t observation_size() const { return obs_size_; }
  // The robot's explored map in memory mode (after the first reset); nullptr otherwise, where
  // none is kept.
  const ExploredMap* explored() const { return memory_ ? &memory_->explored() : nullptr; }
  // Bounds of one step's reward under this configuration and map size.
  double reward_min() const { return reward_min_; }
  double reward_max() const { return reward_max_; }
  std::size_t heap_bytes() const;  // as World::heap_bytes(); the shared file map not included

 private:
  Config config_;
  std::shared_ptr<const Map> file_map_;  // the file generator's map, parsed once
  Random rng_;
  Map map_;
  std::unique_ptr<World> world_;
  FrameStack frames_;
  std::unique_ptr<MemoryObservation> memory_;  // memory mode only: the default pays nothing
  std::size_t obs_size_;
  std::vector<std::uint8_t> owned_obs_;
  std::uint8_t* obs_;
  double reward_min_ = 0.0, reward_max_ = 0.0;
  EpisodeStats no_stats_;
};

}  // namespace svc::sim
