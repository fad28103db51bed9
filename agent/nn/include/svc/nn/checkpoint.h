// Checkpoint files: a protobuf message (proto/svc/checkpoint/v1/checkpoint.proto) behind a
// header with its length and zlib's CRC-32. It holds named networks, optimiser states,
// random generators and counters, key=value metadata (the algorithm and its config), and
// whatever else a program puts into the message itself (a replay memory, a training run).
//
// Every way a file can be wrong - missing, truncated, corrupt, another format version,
// another network architecture - is a CheckpointError saying which, and nothing is copied
// into a network, optimiser or generator unless every part asked for checked out.
#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "svc/nn/optimizer.h"
#include "svc/nn/rng.h"
#include "svc/nn/sequential.h"

namespace svc::checkpoint::v1 {
class Checkpoint;
}  // namespace svc::checkpoint::v1

namespace svc::nn {

class CheckpointError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Version 1 was a hand-written layout without optimiser state; it is refused, not read.
inline constexpr std::uint32_t kCheckpointVersion = 2;

class CheckpointWriter {
 public:
  CheckpointWriter();
  ~CheckpointWriter();

  void set(const std::string& key, const std::string& value);
  // Each copies its part now. A parameter or average that is NaN or infinite is a
  // CheckpointError: a broken state must never replace a good checkpoint.
  void add(const std::string& name, Sequential& network);
  void add(const std::string& name, const Optimizer& optimizer);
  void add(const std::string& name, const Rng& rng);
  void set_counter(const std::string& name, std::uint64_t value);
  void set_number(const std::string& name, double value);
  // The message itself, for the parts this library does not know.
  checkpoint::v1::Checkpoint& message() { return *message_; }

  // Replaces `path` atomically (atomic_file.h): a kill at any moment leaves the old file or
  // the new one, never a mix.
  void save(const std::string& path) const;

 private:
  std::unique_ptr<checkpoint::v1::Checkpoint> message_;
};

class CheckpointReader {
 public:
  // Reads and verifies the whole file (magic, version, length, checksum, number size).
  explicit CheckpointReader(const std::string& path);
  ~CheckpointReader();

  const std::string& path() const { return path_; }
  bool has(const std::string& key) const;
  // Throws CheckpointError when the key is absent.
  const std::string& get(const std::string& key) const;
  // One network: throws CheckpointError unless the file has it with the same architecture
  // and parameter shapes; only then are the values copied in.
  void load(const std::string& name, Sequential& network) const;
  const checkpoint::v1::Checkpoint& message() const { return *message_; }

 private:
  std::string path_;
  std::unique_ptr<checkpoint::v1::Checkpoint> message_;
};

// Restores several parts of one checkpoint all or nothing: each call checks its part against
// the file (throwing CheckpointError when it is missing or does not fit) and stages it;
// apply() then copies every staged part in. A refused checkpoint changes nothing.
class Restore {
 public:
  explicit Restore(const CheckpointReader& reader) : reader_(reader) {}

  Restore& network(const std::string& name, Sequential& network);
  // `params` is the list the optimiser steps: the saved averages must fit it.
  Restore& optimizer(const std::string& name, Optimizer& optimizer,
                     const std::vector<Parameter>& params);
  Restore& rng(const std::string& name, Rng& rng);
  Restore& counter(const std::string& name, std::uint64_t& value);
  Restore& number(const std::string& name, double& value);
  // A part checked by the caller: `commit` runs in apply(), after every check passed.
  Restore& then(std::function<void()> commit);
  void apply();

 private:
  CheckpointError error(const std::string& what) const;

  const CheckpointReader& reader_;
  std::vector<std::function<void()>> commits_;
};

}  // namespace svc::nn
