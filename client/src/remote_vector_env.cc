#include "svc/client/remote_vector_env.h"

#include <algorithm>
#include <stdexcept>

namespace svc {

RemoteVectorEnv::RemoteVectorEnv(std::vector<Client*> clients, const v1::EnvConfig& config,
                                 int num_copies, std::uint64_t seed, v1::AutoresetMode autoreset)
    : num_copies_(num_copies) {
  if (clients.empty()) throw std::invalid_argument("RemoteVectorEnv needs at least one client");
  if (num_copies < 1) throw std::invalid_argument("num_copies must be at least 1");
  const int servers = std::min<int>(static_cast<int>(clients.size()), num_copies);
  int first = 0;
  try {
    for (int k = 0; k < servers; ++k) {
      const int count = num_copies / servers + (k < num_copies % servers ? 1 : 0);
      // Copy i of the whole uses seed + i, whichever server holds it.
      const Made made = clients[k]->make(config, count, seed + std::uint64_t(first), autoreset);
      parts_.push_back({clients[k], made.handle, first, count});
      if (k == 0) spec_ = made.spec;
      first += count;
    }
  } catch (...) {
    close();
    throw;
  }
  spec_.set_num_copies(static_cast<std::uint32_t>(num_copies));
  spec_.set_seed(seed);
  std::size_t size = 1;
  for (auto d : spec_.observation_shape()) size *= d;
  observation_size_ = size;
}

RemoteVectorEnv::RemoteVectorEnv(Client& client, const v1::EnvConfig& config, int num_copies,
                                 std::uint64_t seed, v1::AutoresetMode autoreset)
    : RemoteVectorEnv(std::vector<Client*>{&client}, config, num_copies, seed, autoreset) {}

RemoteVectorEnv::~RemoteVectorEnv() {
  close();
}

namespace {

// Appends one server's part of a result to the whole, its copies shifted by `first`.
void append_part(const Batch& part, int first, Batch& whole) {
  whole.observations.insert(whole.observations.end(), part.observations.begin(),
                            part.observations.end());
  whole.rewards.insert(whole.rewards.end(), part.rewards.begin(), part.rewards.end());
  whole.terminated.insert(whole.terminated.end(), part.terminated.begin(), part.terminated.end());
  whole.truncated.insert(whole.truncated.end(), part.truncated.begin(), part.truncated.end());
  whole.infos.insert(whole.infos.end(), part.infos.begin(), part.infos.end());
  for (int c : part.final_copies) whole.final_copies.push_back(first + c);
  whole.final_observations.insert(whole.final_observations.end(), part.final_observations.begin(),
                                  part.final_observations.end());
  whole.final_infos.insert(whole.final_infos.end(), part.final_infos.begin(),
                           part.final_infos.end());
}

void start_whole(int num_copies, std::size_t observation_size, Batch& whole) {
  whole.num_copies = num_copies;
  whole.observation_size = observation_size;
  whole.observations.clear();
  whole.rewards.clear();
  whole.terminated.clear();
  whole.truncated.clear();
  whole.infos.clear();
  whole.final_copies.clear();
  whole.final_observations.clear();
  whole.final_infos.clear();
}

}  // namespace

const Batch& RemoteVectorEnv::reset(std::optional<std::uint64_t> seed) {
  if (parts_.empty()) throw std::logic_error("RemoteVectorEnv is closed");
  start_whole(num_copies_, observation_size_, batch_);
  for (const Part& p : parts_) {
    const auto part_seed = seed ? std::optional<std::uint64_t>(*seed + p.first) : std::nullopt;
    append_part(p.client->reset(p.handle, part_seed), p.first, batch_);
  }
  return batch_;
}

const Batch& RemoteVectorEnv::reset_with_seeds(std::span<const std::uint64_t> seeds) {
  if (parts_.empty()) throw std::logic_error("RemoteVectorEnv is closed");
  if (seeds.size() != static_cast<std::size_t>(num_copies_)) {
    throw std::invalid_argument("expected " + std::to_string(num_copies_) + " seeds, got " +
                                std::to_string(seeds.size()));
  }
  start_whole(num_copies_, observation_size_, batch_);
  for (const Part& p : parts_) {
    append_part(p.client->reset_with_seeds(p.handle, seeds.subspan(p.first, p.count)), p.first,
                batch_);
  }
  return batch_;
}

const Batch& RemoteVectorEnv::step(std::span<const std::uint8_t> actions) {
  send_step(actions);
  return receive_step();
}

void RemoteVectorEnv::send_step(std::span<const std::uint8_t> actions) {
  if (parts_.empty()) throw std::logic_error("RemoteVectorEnv is closed");
  if (in_flight_ != 0) throw std::logic_error("RemoteVectorEnv: a step is already in flight");
  if (actions.size() != static_cast<std::size_t>(num_copies_)) {
    throw std::invalid_argument("expected " + std::to_string(num_copies_) + " actions, got " +
                                std::to_string(actions.size()));
  }
  // Every server steps at the same time; the replies are collected in order.
  try {
    for (const Part& p : parts_) {
      p.client->send_step(p.handle, actions.subspan(p.first, p.count));
      ++in_flight_;
    }
  } catch (...) {
    drain(0);
    throw;
  }
}

const Batch& RemoteVectorEnv::receive_step() {
  if (in_flight_ != parts_.size() || parts_.empty())
    throw std::logic_error("RemoteVectorEnv: receive_step() without a step in flight");
  std::size_t received = 0;
  try {
    if (parts_.size() == 1) {
      parts_[0].client->receive_step(batch_);  // one server: its batch is the whole
      ++received;
    } else {
      part_batches_.resize(parts_.size());
      for (; received < parts_.size(); ++received)
        parts_[received].client->receive_step(part_batches_[received]);
      start_whole(num_copies_, observation_size_, batch_);
      for (std::size_t k = 0; k < parts_.size(); ++k) {
        append_part(part_batches_[k], parts_[k].first, batch_);
      }
    }
  } catch (...) {
    // Leave no client with a reply still owed, so the next call starts clean.
    drain(received + 1);
    throw;
  }
  in_flight_ = 0;
  return batch_;
}

void RemoteVectorEnv::drain(std::size_t from) {
  for (std::size_t i = from; i < in_flight_; ++i) {
    try {
      parts_[i].client->receive_step();
    } catch (...) {
    }
  }
  in_flight_ = 0;
}

Rendered RemoteVectorEnv::render(int copy, v1::RenderFormat format) {
  for (const Part& p : parts_) {
    if (copy >= p.first && copy < p.first + p.count) {
      return p.client->render(p.handle, copy - p.first, format);
    }
  }
  throw std::out_of_range("no copy " + std::to_string(copy) + " in " + std::to_string(num_copies_) +
                          " copies");
}

void RemoteVectorEnv::close() {
  drain(0);
  for (const Part& p : parts_) {
    try {
      p.client->close(p.handle);
    } catch (...) {
      // The server may be gone or have reaped the handle already: nothing left to free.
    }
  }
  parts_.clear();
}

}  // namespace svc
