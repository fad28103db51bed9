// SVC-A2C's memory of (state, action probabilities, reward, next state, end) tuples: a ring
// buffer of fixed capacity (the oldest tuple goes first) sampled uniformly. Observations are
// kept as their bytes, four times smaller than the network's float input.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "svc/nn/rng.h"
#include "svc/nn/scalar.h"

namespace svc::checkpoint::v1 {
class ReplayMemory;
}  // namespace svc::checkpoint::v1

namespace svc::agent {

// A sample of the memory: the slots drawn (their observations through state() and
// next_state()), and their action inputs, rewards and ends, one column per sample.
struct ReplayBatch {
  std::vector<std::size_t> slots;
  nn::Matrix probabilities;  // actions x batch
  nn::Matrix rewards, ends;  // 1 x batch
};

class ReplayMemory {
 public:
  ReplayMemory(std::size_t capacity, std::size_t observation_size, int num_actions);

  void push(std::span<const std::uint8_t> state, std::span<const nn::Scalar> probabilities,
            float reward, std::span<const std::uint8_t> next_state, bool end);
  // `batch_size` tuples drawn uniformly with replacement; the memory must not be empty.
  ReplayBatch sample(int batch_size, nn::Rng& rng) const;

  // The observation bytes of a slot, as pushed.
  std::span<const std::uint8_t> state(std::size_t slot) const {
    return {states_.data() + slot * observation_size_, observation_size_};
  }
  std::span<const std::uint8_t> next_state(std::size_t slot) const {
    return {next_states_.data() + slot * observation_size_, observation_size_};
  }

  std::size_t size() const { return size_; }
  std::size_t capacity() const { return capacity_; }

  // Checkpoints: every tuple and the ring's position. check() throws std::invalid_argument
  // unless `saved` fits this memory (capacity and sizes); load() of a checked one replaces
  // the contents, so sampling goes on as it would have.
  void save(checkpoint::v1::ReplayMemory& out) const;
  void check(const checkpoint::v1::ReplayMemory& saved) const;
  void load(const checkpoint::v1::ReplayMemory& saved);

 private:
  std::size_t capacity_, observation_size_;
  int num_actions_;
  std::size_t next_ = 0, size_ = 0;
  std::vector<std::uint8_t> states_, next_states_, ends_;
  std::vector<nn::Scalar> probabilities_;
  std::vector<float> rewards_;
};

}  // namespace svc::agent
