// Checkpoint files: named networks plus key=value metadata (the algorithm and its config).
//
// Layout (little-endian):
//   "SVCNNCKP" | u32 version | u32 scalar bytes | u64 payload bytes | u32 CRC-32 of payload
//   payload: metadata (u32 count, then key/value strings), networks (u32 count, then per
//   network: name, architecture string, u32 parameter count, per parameter: name,
//   u32 rows, u32 cols, rows*cols scalars). Strings are u32 length + bytes.
//
// Every way a file can be wrong - missing, truncated, corrupt, another format version,
// another network architecture - is a CheckpointError saying which, and nothing is loaded
// into a network unless the whole file checked out.
#pragma once

#include <cstdint>
#include <map>
#include <stdexcept>
#include <string>
#include <vector>

#include "svc/nn/sequential.h"

namespace svc::nn {

class CheckpointError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

inline constexpr std::uint32_t kCheckpointVersion = 1;

class CheckpointWriter {
 public:
  void set(const std::string& key, const std::string& value) { metadata_[key] = value; }
  // Copies the network's parameters now.
  void add(const std::string& name, Sequential& network);
  // Writes to a temporary file and renames it, so an interrupted save leaves the old file.
  void save(const std::string& path) const;

 private:
  struct Saved {
    std::string name, architecture;
    std::vector<std::pair<std::string, Matrix>> params;
  };
  std::map<std::string, std::string> metadata_;
  std::vector<Saved> networks_;
};

class CheckpointReader {
 public:
  // Reads and verifies the whole file (magic, version, scalar size, length, checksum).
  explicit CheckpointReader(const std::string& path);

  bool has(const std::string& key) const { return metadata_.count(key) != 0; }
  // Throws CheckpointError when the key is absent.
  const std::string& get(const std::string& key) const;
  const std::map<std::string, std::string>& metadata() const { return metadata_; }
  // Throws CheckpointError unless the file has this network with the same architecture
  // and parameter shapes; only then are the values copied in.
  void load(const std::string& name, Sequential& network) const;

 private:
  struct Saved {
    std::string architecture;
    std::vector<std::pair<std::string, Matrix>> params;
  };
  std::string path_;
  std::map<std::string, std::string> metadata_;
  std::map<std::string, Saved> networks_;
};

}  // namespace svc::nn
