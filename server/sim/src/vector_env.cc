#include "svc/sim/vector_env.h"

#include <cstring>
#include <string>

#include "heap_bytes.h"
#include "svc/sim/error.h"

namespace svc::sim {

std::string_view to_string(Autoreset m) {
  switch (m) {
    case Autoreset::kNextStep:
      return "next_step";
    case Autoreset::kSameStep:
      return "same_step";
    case Autoreset::kDisabled:
      return "disabled";
  }
  return "?";
}

VectorEnv::VectorEnv(const Config& config, int num_copies, std::uint64_t seed, Autoreset autoreset)
    : seed_(seed), autoreset_(autoreset) {
  if (num_copies < 1) {
    throw Error(Error::Kind::kInvalidArgument, "num_copies",
                "must be at least 1, got " + std::to_string(num_copies));
  }
  // The first copy validates the configuration and parses a file map once for all.
  auto first = std::make_unique<Env>(config, seed);
  obs_size_ = first->observation_size();
  obs_.assign(obs_size_ * num_copies, 0);
  std::shared_ptr<const Map> file_map = first->file_map();
  first.reset();
  envs_.reserve(num_copies);
  for (int i = 0; i < num_copies; ++i) {
    envs_.push_back(std::make_unique<Env>(config, seed + std::uint64_t(i),
                                          obs_.data() + obs_size_ * i, file_map));
  }
  rewards_.assign(num_copies, 0.0f);
  terminated_.assign(num_copies, 0);
  truncated_.assign(num_copies, 0);
  infos_.assign(num_copies, EpisodeStats{});
  pending_reset_.assign(num_copies, 0);
  has_final_.assign(num_copies, 0);
  if (autoreset_ == Autoreset::kSameStep) {
    final_obs_.assign(obs_size_ * num_copies, 0);
    final_infos_.assign(num_copies, EpisodeStats{});
  }
}

void VectorEnv::check_copies(std::span<const int> copies) const {
  for (std::size_t k = 0; k < copies.size(); ++k) {
    if (copies[k] < 0 || copies[k] >= size()) {
      throw Error(
          Error::Kind::kNotFound, "copies[" + std::to_string(k) + "]",
          "no copy " + std::to_string(copies[k]) + " in " + std::to_string(size()) + " copies");
    }
  }
}

void VectorEnv::restart(int copy, std::optional<std::uint64_t> seed) {
  envs_[copy]->reset(seed);
  rewards_[copy] = 0.0f;
  terminated_[copy] = truncated_[copy] = 0;
  pending_reset_[copy] = has_final_[copy] = 0;
  infos_[copy] = envs_[copy]->stats();
}

void VectorEnv::reset(std::optional<std::uint64_t> seed, std::span<const int> copies) {
  check_copies(copies);
  const auto seed_of = [&](int i) {
    return seed ? std::optional<std::uint64_t>(*seed + std::uint64_t(i)) : std::nullopt;
  };
  if (copies.empty()) {
    for (int i = 0; i < size(); ++i) restart(i, seed_of(i));
  } else {
    for (int i : copies) restart(i, seed_of(i));
  }
}

void VectorEnv::reset(std::span<const std::uint64_t> seeds, std::span<const int> copies) {
  const std::size_t resets = copies.empty() ? envs_.size() : copies.size();
  if (seeds.size() != resets) {
    throw Error(Error::Kind::kInvalidArgument, "seeds",
                (copies.empty() ? "expected one seed per copy ("
                                : "expected one seed per entry of copies (") +
                    std::to_string(resets) + "), got " + std::to_string(seeds.size()));
  }
  check_copies(copies);
  for (std::size_t k = 0; k < seeds.size(); ++k) {
    restart(copies.empty() ? static_cast<int>(k) : copies[k], seeds[k]);
  }
}

void VectorEnv::check_actions(std::span<const std::uint8_t> actions) const {
  if (actions.size() != envs_.size()) {
    throw Error(Error::Kind::kInvalidArgument, "actions",
                "expected one action per copy (" + std::to_string(envs_.size()) + "), got " +
                    std::to_string(actions.size()));
  }
  for (std::size_t i = 0; i < actions.size(); ++i) {
    if (actions[i] >= kNumActions) {
      throw Error(Error::Kind::kInvalidArgument, "actions[" + std::to_string(i) + "]",
                  "must be 0..4 (UP, LEFT, RIGHT, DOWN, STOP), got " + std::to_string(actions[i]));
    }
    const Env& env = *envs_[i];
    if (!env.started()) {
      throw Error(Error::Kind::kFailedPrecondition, "actions[" + std::to_string(i) + "]",
                  "copy " + std::to_string(i) + " has not been reset yet: reset first");
    }
    if (autoreset_ == Autoreset::kDisabled && env.ended()) {
      throw Error(Error::Kind::kFailedPrecondition, "actions[" + std::to_string(i) + "]",
                  "copy " + std::to_string(i) +
                      "'s episode has ended and autoreset is disabled: reset it first");
    }
  }
}

void VectorEnv::step(std::span<const std::uint8_t> actions) {
  check_actions(actions);
  step_range(actions, 0, size());
}

void VectorEnv::step_range(std::span<const std::uint8_t> actions, int begin, int end) {
  // What the copies ahead will read is asked for while this one steps (Env::prefetch_env and
  // the rest), so that their cache misses overlap instead of coming one after another.
  constexpr int kAhead = 6;
  const auto ask = [&](int i) {
    const auto in_range = [&](int copy) { return copy >= begin && copy < end; };
    if (in_range(i + 3 * kAhead)) envs_[i + 3 * kAhead]->prefetch_env();
    if (in_range(i + 2 * kAhead)) envs_[i + 2 * kAhead]->prefetch_world();
    if (in_range(i + kAhead) && !pending_reset_[i + kAhead])
      envs_[i + kAhead]->prefetch(actions[i + kAhead]);
  };
  for (int i = begin - 3 * kAhead; i < begin; ++i) ask(i);
  for (int i = begin; i < end; ++i) {
    ask(i);
    Env& env = *envs_[i];
    has_final_[i] = 0;
    if (pending_reset_[i]) {
      // Next-step mode: this step only starts the copy's next episode.
      env.reset();
      pending_reset_[i] = 0;
      rewards_[i] = 0.0f;
      terminated_[i] = truncated_[i] = 0;
      infos_[i] = env.stats();
      continue;
    }
    const StepOutcome out = env.step(actions[i]);
    rewards_[i] = static_cast<float>(out.reward);
    terminated_[i] = out.terminated;
    truncated_[i] = out.truncated;
    infos_[i] = env.stats();
    if (!(out.terminated || out.truncated)) continue;
    if (autoreset_ == Autoreset::kNextStep) {
      pending_reset_[i] = 1;
    } else if (autoreset_ == Autoreset::kSameStep) {
      has_final_[i] = 1;
      std::memcpy(final_obs_.data() + obs_size_ * i, obs_.data() + obs_size_ * i, obs_size_);
      final_infos_[i] = infos_[i];
      env.reset();
      infos_[i] = env.stats();
    }
  }
}

std::vector<int> VectorEnv::final_copies() const {
  std::vector<int> out;
  for (int i = 0; i < size(); ++i) {
    if (has_final_[i]) out.push_back(i);
  }
  return out;
}

std::span<const std::uint8_t> VectorEnv::final_observation(int copy) const {
  return {final_obs_.data() + obs_size_ * copy, obs_size_};
}

std::size_t VectorEnv::heap_bytes() const {
  std::size_t n = heap_bytes_of(obs_, envs_, rewards_, terminated_, truncated_, infos_,
                                pending_reset_, has_final_, final_obs_, final_infos_);
  for (const auto& env : envs_) n += sizeof(Env) + env->heap_bytes();
  // The copies share one parsed file map.
  if (const auto& map = envs_.front()->file_map()) n += sizeof(Map) + heap_bytes_of(map->cells);
  return n;
}

}  // namespace svc::sim
