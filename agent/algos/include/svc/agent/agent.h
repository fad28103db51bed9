// What every agent is to the programs that drive it: given the observations of all copies of
// a vector environment it answers one action each (act), and it is told what each action led
// to (observe). A learner learns inside observe(); a planner may keep per-copy memory and
// forget it when a copy's episode ends. The driver owns the environment, so an agent never
// talks to a server and every agent is driven - and measured - the same way.
#pragma once

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <span>
#include <string_view>
#include <vector>

#include "svc/client/client.h"

namespace svc::nn {
class CheckpointWriter;
class CheckpointReader;
}  // namespace svc::nn

namespace svc::agent {

// The observations of `count` copies, each `size` bytes (uint8[frames][side][side]).
struct Observations {
  std::span<const std::uint8_t> data;
  int count = 0;
  std::size_t size = 0;
  std::span<const std::uint8_t> operator[](int copy) const {
    return data.subspan(static_cast<std::size_t>(copy) * size, size);
  }
};

// One step of every copy.
struct Transition {
  Observations observations;  // what act() was given
  std::span<const std::uint8_t> actions;
  std::span<const float> rewards;
  std::span<const std::uint8_t> terminated, truncated;
  // Where each action led; for a copy whose episode just ended, that episode's last
  // observation (the next act() sees the new episode's first one instead).
  Observations next_observations;
};

// How an evaluated learner picks its action from its policy's distribution p: a sample of p
// flattened or sharpened by a temperature T (p^(1/T) renormalised, which is the softmax of
// the logits divided by T; T = 1 is the policy as trained), or its most likely action.
// Training always samples at T = 1: the policy-gradient losses assume the actions came from p.
struct ActionChoice {
  bool most_likely = false;
  double temperature = 1.0;
};

// Fills `next` with where each copy's action led (Transition::next_observations) from a
// same-step-autoreset batch: its observations, with the ended copies' last observations put
// back in place of their new episodes' first ones.
inline void where_actions_led(const Batch& batch, std::size_t observation_size,
                              std::vector<std::uint8_t>& next) {
  next = batch.observations;
  for (std::size_t k = 0; k < batch.final_copies.size(); ++k) {
    std::copy_n(
        batch.final_observations.begin() + static_cast<std::ptrdiff_t>(k * observation_size),
        observation_size,
        next.begin() + static_cast<std::ptrdiff_t>(batch.final_copies[k] * observation_size));
  }
}

class Agent {
 public:
  virtual ~Agent() = default;
  virtual std::string_view algorithm() const = 0;

  // One action per copy (0 UP, 1 LEFT, 2 RIGHT, 3 DOWN, 4 STOP).
  virtual void act(const Observations& observations, std::span<std::uint8_t> actions) = 0;
  // Called after every step with the step's outcome, in training and evaluation alike.
  virtual void observe(const Transition& /*transition*/) {}
  // The learner's heavy work (its gradient updates), which the training loop calls while the
  // server steps the environment: between act() and the next observe(). An agent that
  // learns inside observe() need not override it. Its update then trails act() by one step
  // (the actions of the step in flight came from the weights before it), as in any
  // pipelined actor-learner.
  virtual void learn() {}
  // Waits for whatever learn() left running (a2c's update_lag: the update in flight), so
  // that updates() and the weights hold it; the training loop calls it at its end.
  virtual void finish_learning() {}

  // Evaluation's action choice (the most likely action, or a sample at a temperature);
  // agents without a distribution over actions (random, greedy) ignore it.
  virtual void set_action_choice(const ActionChoice& /*choice*/) {}

  // How far training has come, 0 at the start to 1 at the planned last step, told by the
  // training loop before every act(): for schedules such as a learning rate decaying to 0.
  virtual void set_training_progress(double /*fraction*/) {}

  // A learner learns from observe() only in training mode; evaluation freezes it.
  virtual bool learns() const { return false; }
  virtual void set_training(bool /*training*/) {}
  virtual std::uint64_t updates() const { return 0; }  // gradient updates so far

  // The learned state, for checkpoints (the driver adds the algorithm and its parameters).
  virtual void save(nn::CheckpointWriter& /*writer*/) {}
  virtual void load(const nn::CheckpointReader& /*reader*/) {}
};

}  // namespace svc::agent
