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
  const auto rows = static_cast<Eigen::Index>(observation_size_);
  ReplayBatch b;
  b.states.resize(rows, batch_size);
  b.next_states.resize(rows, batch_size);
  b.probabilities.resize(num_actions_, batch_size);
  b.rewards.resize(1, batch_size);
  b.ends.resize(1, batch_size);
  constexpr nn::Scalar kScale = nn::Scalar(1) / nn::Scalar(255);
  for (int j = 0; j < batch_size; ++j) {
    const std::size_t k = rng.below(static_cast<std::uint32_t>(size_));
    const std::uint8_t* s = states_.data() + k * observation_size_;
    const std::uint8_t* n = next_states_.data() + k * observation_size_;
    for (Eigen::Index r = 0; r < rows; ++r) {
      b.states(r, j) = static_cast<nn::Scalar>(s[r]) * kScale;
      b.next_states(r, j) = static_cast<nn::Scalar>(n[r]) * kScale;
    }
    for (int a = 0; a < num_actions_; ++a)
      b.probabilities(a, j) = probabilities_[k * static_cast<std::size_t>(num_actions_) + a];
    b.rewards(0, j) = rewards_[k];
    b.ends(0, j) = ends_[k];
  }
  return b;
}

}  // namespace svc::agent
