// A handle of N copies on one or several servers, used like Gymnasium's vector env.
#pragma once

#include <memory>
#include <optional>
#include <span>
#include <vector>

#include "svc/client/client.h"

namespace svc {

class RemoteVectorEnv {
 public:
  // Makes `num_copies` copies spread as evenly as possible over `clients` (copy i of the
  // whole uses seed + i, whichever server holds it). The clients must outlive this.
  RemoteVectorEnv(std::vector<Client*> clients, const v1::EnvConfig& config, int num_copies,
                  std::uint64_t seed, v1::AutoresetMode autoreset = v1::AUTORESET_MODE_NEXT_STEP);
  RemoteVectorEnv(Client& client, const v1::EnvConfig& config, int num_copies, std::uint64_t seed,
                  v1::AutoresetMode autoreset = v1::AUTORESET_MODE_NEXT_STEP);
  ~RemoteVectorEnv();  // closes the handles, ignoring errors
  RemoteVectorEnv(const RemoteVectorEnv&) = delete;
  RemoteVectorEnv& operator=(const RemoteVectorEnv&) = delete;

  int num_copies() const { return num_copies_; }
  const v1::EnvSpec& spec() const { return spec_; }  // of one copy; num_copies is the total
  std::size_t observation_size() const { return observation_size_; }

  // The result covers all copies in order, whichever servers hold them.
  const Batch& reset(std::optional<std::uint64_t> seed = std::nullopt);
  // One seed per copy of the whole (copy i re-seeded with seeds[i]), whichever server holds it.
  const Batch& reset_with_seeds(std::span<const std::uint64_t> seeds);
  const Batch& step(std::span<const std::uint8_t> actions);  // steps every server at once
  // step() in two halves, so the caller can compute while the servers step: send_step()
  // returns once the requests are sent; receive_step() waits for the replies. Exactly one
  // receive_step() must follow each send_step().
  void send_step(std::span<const std::uint8_t> actions);
  const Batch& receive_step();
  Rendered render(int copy, v1::RenderFormat format = v1::RENDER_FORMAT_PNG);
  void close();

 private:
  struct Part {
    Client* client;
    std::uint64_t handle;
    int first;  // index of its first copy in the whole
    int count;
  };
  // Waits out the replies still owed by parts [from, in_flight_), ignoring their errors.
  void drain(std::size_t from);

  std::vector<Part> parts_;
  v1::EnvSpec spec_;
  int num_copies_ = 0;
  std::size_t observation_size_ = 0;
  Batch batch_;
  std::vector<Batch> part_batches_;  // reused from step to step
  std::size_t in_flight_ = 0;        // parts sent a step and not yet received
};

}  // namespace svc
