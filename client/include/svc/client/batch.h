// What the client's calls hand back, decoded from the wire into flat buffers: a loop over
// thousands of steps reuses one Batch (Client::step(handle, actions, batch)) instead of
// allocating protobuf messages per step.
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "svc/client/info.h"
#include "svc/v1/svc.pb.h"

namespace svc {

// One reset's or step's result for every copy of a handle.
struct Batch {
  int num_copies = 0;
  std::size_t observation_size = 0;        // bytes of one copy's observation
  std::vector<std::uint8_t> observations;  // num_copies * observation_size
  std::vector<float> rewards;
  std::vector<std::uint8_t> terminated, truncated;
  std::vector<Info> infos;
  // Same-step autoreset: the copies that ended, with their episode's last observation/info.
  std::vector<int> final_copies;
  std::vector<std::uint8_t> final_observations;  // final_copies.size() * observation_size
  std::vector<Info> final_infos;

  std::span<const std::uint8_t> observation(int copy) const {
    return {observations.data() + copy * observation_size, observation_size};
  }
};

struct Rendered {
  int height = 0, width = 0, channels = 3;
  v1::RenderFormat format = v1::RENDER_FORMAT_PNG;
  std::string data;  // PNG bytes or raw RGB
};

struct Made {
  std::uint64_t handle = 0;
  v1::EnvSpec spec;
};

}  // namespace svc
