#include "svc/sim/env.h"

#include <algorithm>
#include <initializer_list>
#include <string>

#include "heap_bytes.h"
#include "svc/sim/error.h"

namespace svc::sim {
namespace {

// A generator may draw a map without a free cell (tiny maps, extreme thresholds): it draws
// again from the same stream, so the result stays deterministic.
constexpr int kMaxMapDraws = 64;

Position draw_start(const Map& map, Random& rng) {
  const int free = static_cast<int>(map.cells.size()) - map.count(Cell::kWall);
  std::uint32_t nth = rng.below(static_cast<std::uint32_t>(free));
  for (std::size_t i = 0; i < map.cells.size(); ++i) {
    if (map.cells[i] != Cell::kWall && nth-- == 0) {
      return {static_cast<int>(i / map.width), static_cast<int>(i % map.width)};
    }
  }
  return {};
}

}  // namespace

Env::Env(Config config, std::uint64_t seed, std::uint8_t* obs_storage,
         std::shared_ptr<const Map> file_map)
    : config_(std::move(config)), rng_(seed), frames_(config_), obs_size_(0), obs_(nullptr) {
  config_.validate();
  if (config_.generator == Generator::kFile) {
    file_map_ =
        file_map ? std::move(file_map) : std::make_shared<const Map>(load_configured_map(config_));
    config_.height = file_map_->height;
    config_.width = file_map_->width;
  }
  frames_ = FrameStack(config_);
  if (config_.observation == ObservationMode::kMemory) {
    memory_ = std::make_unique<MemoryObservation>(config_);
  }
  obs_size_ = config_.observation_size();
  if (obs_storage) {
    obs_ = obs_storage;
  } else {
    owned_obs_.assign(obs_size_, 0);
    obs_ = owned_obs_.data();
  }

  // The most dirt a terminating event can be charged for: every cell that can hold dirt.
  const double max_dirt =
      file_map_ ? file_map_->count(Cell::kDirt) : double(config_.height - 2) * (config_.width - 2);
  const double first_revisit =
      std::max(config_.reward_visited_min, config_.reward_visited + config_.reward_revisit);
  const double last_revisit =
      std::max(config_.reward_visited_min, config_.reward_visited + config_.reward_revisit * 255);
  std::vector<double> rewards = {0.0,  // an autoreset step
                                 config_.reward_dirt,
                                 config_.reward_clean,
                                 config_.reward_heavy_dirt,
                                 first_revisit,
                                 last_revisit,
                                 config_.stop_penalty_per_dirt * max_dirt};
  if (config_.collision == Collision::kBump) {
    rewards.push_back(config_.bump_penalty);
  } else {
    rewards.push_back(config_.wall_penalty_per_dirt * max_dirt);
  }
  reward_min_ = *std::min_element(rewards.begin(), rewards.end());
  reward_max_ = *std::max_element(rewards.begin(), rewards.end());
}

void Env::reset(std::optional<std::uint64_t> seed) {
  if (seed) rng_.reseed(*seed);
  if (file_map_) {
    map_ = *file_map_;
  } else {
    int draws = 0;
    do {
      if (++draws > kMaxMapDraws) {
        throw ConfigError("generator", "the " + std::string(to_string(config_.generator)) +
                                           " generator keeps drawing maps without a free cell");
      }
      map_ = generate_map(config_, rng_);
    } while (map_.count(Cell::kWall) == static_cast<int>(map_.cells.size()));
  }
  const Position start = map_.start ? *map_.start : draw_start(map_, rng_);
  if (world_) {
    world_->reset(map_, start);
  } else {
    world_ = std::make_unique<World>(config_, map_, start);
  }
  if (memory_) {
    memory_->reset(*world_, obs_);
  } else {
    frames_.reset(*world_, obs_);
  }
}

StepOutcome Env::step(int action) {
  if (action < 0 || action >= kNumActions) {
    throw Error(Error::Kind::kInvalidArgument, "action",
                "must be 0..4 (UP, LEFT, RIGHT, DOWN, STOP), got " + std::to_string(action));
  }
  if (!world_) throw Error(Error::Kind::kFailedPrecondition, "", "call reset() before step()");
  if (world_->ended()) {
    throw Error(Error::Kind::kFailedPrecondition, "",
                "the episode has ended; call reset() to start another");
  }
  const StepOutcome out = world_->step(static_cast<Action>(action));
  if (memory_) {
    memory_->push(*world_, obs_);
  } else {
    frames_.push(*world_, obs_);
  }
  return out;
}

const World& Env::world() const {
  if (!world_) throw Error(Error::Kind::kFailedPrecondition, "", "call reset() first");
  return *world_;
}

std::size_t Env::heap_bytes() const {
  std::size_t n = heap_bytes_of(config_.map_data, config_.map_path, map_.cells, owned_obs_);
  if (world_) n += sizeof(World) + world_->heap_bytes();
  if (memory_) n += sizeof(MemoryObservation) + memory_->heap_bytes();
  return n;
}

}  // namespace svc::sim
