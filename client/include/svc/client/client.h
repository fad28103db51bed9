// svc::Client: one connection to an svc-server, speaking protocol v1 (proto/svc/v1/svc.proto).
//
// Every call has a deadline (ClientOptions::deadline, 10 s by default): a dead or absent
// server is a TimeoutError within it, never a hang. After a timeout the client drops its
// socket and opens a fresh one (the Lazy Pirate pattern) and says hello again on the next
// call, so a restarted server is picked up; a handle the new server does not know is then a
// ServerError with code NOT_FOUND.
#pragma once

#include <chrono>
#include <cstdint>
#include <memory>
#include <optional>
#include <span>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "svc/v1/svc.pb.h"
#include "svc/v1/vocabulary.h"

namespace svc {

// The server answered with an Error.
class ServerError : public std::runtime_error {
 public:
  ServerError(v1::Error::Code code, std::string field, const std::string& message);
  v1::Error::Code code() const { return code_; }
  const std::string& field() const { return field_; }

 private:
  v1::Error::Code code_;
  std::string field_;
};

// No answer within the deadline.
class TimeoutError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// The server speaks another protocol version, or answered something that is not protocol v1.
class ProtocolError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct ClientOptions {
  std::chrono::milliseconds deadline{10'000};
  std::string client_name = "svc-client";
  // CurveZMQ: the server's public key and this client's key pair (Z85 text, 40 chars).
  // All empty: plaintext.
  std::string curve_server_key;
  std::string curve_public_key;
  std::string curve_secret_key;
  // Large batch replies are hundreds of KiB; glibc returns such buffers to the kernel on
  // free and page-faults them back in on the next step, which costs more than the step
  // (5-10 ms per 500 KiB reply on a paravirtualised VM). When true, the first Client raises
  // the process's malloc mmap and trim thresholds (mallopt) so freed memory is kept for
  // reuse. Set false if the program tunes malloc itself.
  bool tune_allocator = true;
};

// The metrics of one copy's episode so far (docs/world.md, Infos and metrics): a member per
// field of svc.proto's Infos, of its type and name (`episode_return` is the metric "return").
// metric_names() and metric() reach them by the metrics' names, for code that lists them all.
struct Info {
#define SVC_CLIENT_INFO_MEMBER(field, spec_name, type) type field = 0;
  SVC_V1_METRICS(SVC_CLIENT_INFO_MEMBER)
#undef SVC_CLIENT_INFO_MEMBER
};

// The metrics' names (docs/world.md, Infos and metrics), in svc.proto's order.
const std::vector<std::string>& metric_names();
// The metric named `name`; std::invalid_argument for an unknown one.
double metric(const Info& info, std::string_view name);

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

class Client {
 public:
  explicit Client(std::string endpoint, ClientOptions options = {});
  ~Client();
  Client(const Client&) = delete;
  Client& operator=(const Client&) = delete;

  const std::string& endpoint() const { return endpoint_; }
  const ClientOptions& options() const { return options_; }

  // The handshake; done by the first call of any other kind, and again after a reconnect.
  const v1::HelloResponse& hello();

  Made make(const v1::EnvConfig& config, int num_copies = 1, std::uint64_t seed = 0,
            v1::AutoresetMode autoreset = v1::AUTORESET_MODE_NEXT_STEP);
  Batch reset(std::uint64_t handle, std::optional<std::uint64_t> seed = std::nullopt,
              std::span<const int> copies = {});
  // Gymnasium's reset(seed=[s0, s1, ...]): copy i re-seeded with seeds[i], or, with `copies`,
  // copies[k] with seeds[k] (one seed per entry). A server that predates per-copy seeds
  // ignores them: that is a ServerError UNIMPLEMENTED naming "seeds".
  Batch reset_with_seeds(std::uint64_t handle, std::span<const std::uint64_t> seeds,
                         std::span<const int> copies = {});
  Batch step(std::uint64_t handle, std::span<const std::uint8_t> actions);
  Rendered render(std::uint64_t handle, int copy = 0,
                  v1::RenderFormat format = v1::RENDER_FORMAT_PNG);
  void close(std::uint64_t handle);
  std::chrono::nanoseconds ping();

  // The same into `out`, reusing its buffers: a warm loop allocates nothing per step.
  void step(std::uint64_t handle, std::span<const std::uint8_t> actions, Batch& out);

  // Pipelining, for stepping several servers at once: send now, collect later, in order.
  void send_step(std::uint64_t handle, std::span<const std::uint8_t> actions);
  Batch receive_step();
  void receive_step(Batch& out);

  // One raw round trip (for tools and tests): fills request_id, returns the response.
  v1::Response call(v1::Request request);

 private:
  struct Impl;
  std::string endpoint_;
  ClientOptions options_;
  std::unique_ptr<Impl> impl_;
};

// Sets an EnvConfig field by its name in svc.proto ("height", "generator"), the value as
// text ("12", "rooms", "bump", "0.5"). Throws std::invalid_argument naming the field.
// Enum values may be given in full ("GENERATOR_ROOMS"), by their short name in any case
// ("rooms", "Bump", "gray") or by number. The extra name "map_file" reads a map file on this
// machine into map_data (the server never reads files).
void set_config_field(v1::EnvConfig& config, const std::string& name, const std::string& value);

// An autoreset mode by name as set_config_field takes enums: "next_step", "same_step",
// "disabled" or the full AUTORESET_MODE_ names. Throws std::invalid_argument.
v1::AutoresetMode parse_autoreset_mode(const std::string& value);

}  // namespace svc
