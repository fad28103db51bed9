// svc::Client: one connection to an svc-server, speaking protocol v1 (proto/svc/v1/svc.proto).
//
// Every call has a deadline (ClientOptions::deadline, 10 s by default): a dead or absent
// server is a TimeoutError within it, never a hang. After a timeout the client drops its
// socket and opens a fresh one (the Lazy Pirate pattern) and says hello again on the next
// call, so a restarted server is picked up; a handle the new server does not know is then a
// ServerError with code NOT_FOUND.
//
// This header also brings in errors.h, info.h, batch.h and config_field.h, what a Client's
// calls throw, return and take, so that one include is all a program of the library needs.
#pragma once

#include <chrono>
#include <cstdint>
#include <memory>
#include <optional>
#include <span>
#include <string>

#include "svc/client/batch.h"
#include "svc/client/config_field.h"
#include "svc/client/errors.h"
#include "svc/client/info.h"
#include "svc/v1/svc.pb.h"

namespace svc {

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

}  // namespace svc
