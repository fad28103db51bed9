// N copies of one environment stepped by one call, with their N observations in one
// contiguous buffer: the shape the server sends. Copy i of a VectorEnv made with seed s uses
// seed s + i. The autoreset modes are Gymnasium 1.x's (docs/world.md, Vector environments).
#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <span>
#include <string_view>
#include <vector>

#include "svc/sim/config.h"
#include "svc/sim/env.h"
#include "svc/sim/episode_stats.h"

namespace svc::sim {

enum class Autoreset { kNextStep, kSameStep, kDisabled };
std::string_view to_string(Autoreset m);

class VectorEnv {
 public:
  // Throws ConfigError / MapError as Env does, and Error for num_copies < 1.
  VectorEnv(const Config& config, int num_copies, std::uint64_t seed,
            Autoreset autoreset = Autoreset::kNextStep);

  // Resets the given copies (all when empty); with a seed, copy i restarts from seed + i.
  // Rewards and flags of the reset copies become 0. Throws Error(kNotFound) for a bad index.
  void reset(std::optional<std::uint64_t> seed = std::nullopt, std::span<const int> copies = {});
  // The same with one seed per copy reset: copies[k] (copy k when `copies` is empty) restarts
  // from seeds[k] itself, as an Env made with seeds[k] would. Everything is checked before any
  // copy is reset, so a rejected call changes nothing: Error(kInvalidArgument) for a wrong
  // number of seeds, Error(kNotFound) for a bad index.
  void reset(std::span<const std::uint64_t> seeds, std::span<const int> copies);

  // Steps every copy with its action (one byte each). Everything is checked before any copy
  // moves, so a rejected call changes nothing: Error(kInvalidArgument) for a wrong count or
  // an action outside 0..4, Error(kFailedPrecondition) for an ended copy when autoreset is
  // disabled.
  void step(std::span<const std::uint8_t> actions);

  // The same in two halves, so a server can step disjoint ranges on several threads:
  // check_actions() once, then step_range() over a partition of [0, size()).
  void check_actions(std::span<const std::uint8_t> actions) const;
  void step_range(std::span<const std::uint8_t> actions, int begin, int end);

  int size() const { return static_cast<int>(envs_.size()); }
  const Config& config() const { return envs_.front()->config(); }
  Autoreset autoreset() const { return autoreset_; }
  std::uint64_t seed() const { return seed_; }
  const Env& env(int i) const { return *envs_[i]; }
  std::size_t observation_size() const { return obs_size_; }

  // Results of the last reset or step, one entry per copy.
  std::span<const std::uint8_t> observations() const { return obs_; }
  std::span<const float> rewards() const { return rewards_; }
  std::span<const std::uint8_t> terminated() const { return terminated_; }
  std::span<const std::uint8_t> truncated() const { return truncated_; }
  std::span<const EpisodeStats> infos() const { return infos_; }

  // Same-step mode: the copies whose episode ended in the last step, ascending, with the
  // ended episode's last observation and info.
  std::vector<int> final_copies() const;
  std::span<const std::uint8_t> final_observation(int copy) const;
  const EpisodeStats& final_info(int copy) const { return final_infos_[copy]; }
  std::size_t heap_bytes() const;  // as World::heap_bytes(), the shared file map once

 private:
  void check_copies(std::span<const int> copies) const;
  void restart(int copy, std::optional<std::uint64_t> seed);

  std::uint64_t seed_;
  Autoreset autoreset_;
  std::size_t obs_size_;
  std::vector<std::uint8_t> obs_;  // before envs_: they keep their observation in it
  std::vector<std::unique_ptr<Env>> envs_;
  std::vector<float> rewards_;
  std::vector<std::uint8_t> terminated_, truncated_;
  std::vector<EpisodeStats> infos_;
  std::vector<std::uint8_t> pending_reset_;  // next-step mode: the copy ended last step
  std::vector<std::uint8_t> has_final_;
  std::vector<std::uint8_t> final_obs_;
  std::vector<EpisodeStats> final_infos_;
};

}  // namespace svc::sim
