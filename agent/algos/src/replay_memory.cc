#include "svc/agent/replay_memory.h"

#include <algorithm>
#include <stdexcept>
#include <string>

#include "svc/checkpoint/v1/checkpoint.pb.h"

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

void ReplayMemory::save(checkpoint::v1::ReplayMemory& out) const {
  out.set_capacity(capacity_);
  out.set_observation_size(observation_size_);
  out.set_num_actions(static_cast<std::uint32_t>(num_actions_));
  out.set_next(next_);
  out.set_size(size_);
  // Until the ring is full the tuples are slots 0..size-1, afterwards every slot.
  const std::size_t bytes = size_ * observation_size_;
  out.set_states(reinterpret_cast<const char*>(states_.data()), bytes);
  out.set_next_states(reinterpret_cast<const char*>(next_states_.data()), bytes);
  out.mutable_action_inputs()->Assign(
      probabilities_.begin(),
      probabilities_.begin() + static_cast<std::ptrdiff_t>(size_ * num_actions_));
  out.mutable_rewards()->Assign(rewards_.begin(),
                                rewards_.begin() + static_cast<std::ptrdiff_t>(size_));
  out.set_ends(reinterpret_cast<const char*>(ends_.data()), size_);
}

void ReplayMemory::check(const checkpoint::v1::ReplayMemory& m) const {
  auto fail = [](const std::string& what) { throw std::invalid_argument("replay memory " + what); };
  if (m.capacity() != capacity_ || m.observation_size() != observation_size_ ||
      m.num_actions() != static_cast<std::uint32_t>(num_actions_))
    fail("of " + std::to_string(m.capacity()) + " tuples of " +
         std::to_string(m.observation_size()) + " bytes and " + std::to_string(m.num_actions()) +
         " actions in the file, " + std::to_string(capacity_) + " of " +
         std::to_string(observation_size_) + " and " + std::to_string(num_actions_) + " here");
  const std::uint64_t n = m.size();
  if (n > capacity_ || m.next() >= capacity_ || (n < capacity_ && m.next() != n))
    fail("position out of range (corrupt file)");
  if (m.states().size() != n * observation_size_ ||
      m.next_states().size() != n * observation_size_ ||
      static_cast<std::uint64_t>(m.action_inputs_size()) != n * num_actions_ ||
      static_cast<std::uint64_t>(m.rewards_size()) != n || m.ends().size() != n)
    fail("contents do not match its size (corrupt file)");
}

void ReplayMemory::load(const checkpoint::v1::ReplayMemory& m) {
  check(m);
  next_ = m.next();
  size_ = m.size();
  std::copy(m.states().begin(), m.states().end(), states_.begin());
  std::copy(m.next_states().begin(), m.next_states().end(), next_states_.begin());
  std::copy(m.action_inputs().begin(), m.action_inputs().end(), probabilities_.begin());
  std::copy(m.rewards().begin(), m.rewards().end(), rewards_.begin());
  std::copy(m.ends().begin(), m.ends().end(), ends_.begin());
}

}  // namespace svc::agent
