#include "svc/agent/replay_memory.h"

#include <algorithm>
#include <stdexcept>

namespace svc::agent {

ReplayMemory::ReplayMemory(std::size_t capacity, std::size_t observation_size, int num_actions)
    : capacity_(capacity),
      observation_size_(observation_size),
      num_actions_(num_actions),
      states_(capacity * observation_size),
      next_states_(capacity * observation_size),
      ends_(capacity),
      probabilities_(capacity * static_cast<std::size_t>(num_actions)),
      rewards_(capacity) {
  if (capacity == 0) throw std::invalid_argument("replay memory: capacity must be positive");
}

void ReplayMemory::push(std::span<const std::uint8_t> state,
                        std::span<const nn::Scalar> probabilities, float reward,
                        std::span<const std::uint8_t> next_state, bool end) {
  std::copy(state.begin(), state.end(), states_.begin() + next_ * observation_size_);
  std::copy(next_state.begin(), next_state.end(), next_states_.begin() + next_ * observation_size_);
  std::copy(probabilities.begin(), probabilities.end(),
            probabilities_.begin() + next_ * static_cast<std::size_t>(num_actions_));
  rewards_[next_] = reward;
  ends_[next_] = end ? 1 : 0;
  next_ = (next_ + 1) % capacity_;
  size_ = std::min(size_ + 1, capacity_);
}

ReplayBatch ReplayMemory::sample(int batch_size, nn::Rng& rng) const {
  if (size_ == 0) throw std::logic_error("replay memory: sampling an empty memory");
  ReplayBatch b;
  b.slots.resize(static_cast<std::size_t>(batch_size));
  b.probabilities.resize(num_actions_, batch_size);
  b.rewards.resize(1, batch_size);
  b.ends.resize(1, batch_size);
  for (int j = 0; j < batch_size; ++j) {
    const std::size_t k = rng.below(static_cast<std::uint32_t>(size_));
    b.slots[static_cast<std::size_t>(j)] = k;
    for (int a = 0; a < num_actions_; ++a)
      b.probabilities(a, j) = probabilities_[k * static_cast<std::size_t>(num_actions_) + a];
    b.rewards(0, j) = rewards_[k];
    b.ends(0, j) = ends_[k];
  }
  return b;
}

}  // namespace svc::agent
