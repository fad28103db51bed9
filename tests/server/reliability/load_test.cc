// Load: C concurrent clients, each stepping its own handle S times over loopback against a
// real svc-server, every reply checked against its request id (nothing misrouted, nothing
// lost) and against the observation, reward and flags its seed must give, computed
// in-process with the simulator (nothing wrong). Prints the totals and the throughput; exits
// non-zero on any lost, misrouted or wrong reply.
//   load_test --server build/server/daemon/svc-server --clients 64 --steps 10000
#include <CLI/CLI.hpp>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <thread>
#include <vector>
#include <zmq.hpp>

#include "server_process.h"
#include "svc/sim/random.h"
#include "svc/sim/vector_env.h"
#include "svc/v1/svc.pb.h"

namespace {

struct Tally {
  std::atomic<long> replies{0}, lost{0}, misrouted{0}, wrong{0}, errors{0};
};

constexpr int kCopies = 4;

svc::sim::Config world() {
  svc::sim::Config c;
  c.height = 24;
  c.width = 24;
  c.max_steps = 150;  // short episodes, so autoresets are part of the load
  c.collision = svc::sim::Collision::kTerminate;
  return c;
}

class Connection {
 public:
  Connection(zmq::context_t& context, const std::string& endpoint, int client)
      : socket_(context, zmq::socket_type::dealer) {
    socket_.set(zmq::sockopt::routing_id, "load-client-" + std::to_string(client));
    socket_.set(zmq::sockopt::linger, 0);
    socket_.connect(endpoint);
  }

  // One round trip; false when no reply came within the deadline.
  bool call(const svc::v1::Request& request, svc::v1::Response& response) {
    const std::string bytes = request.SerializeAsString();
    socket_.send(zmq::buffer(bytes), zmq::send_flags::none);
    zmq::pollitem_t items[] = {{socket_.handle(), 0, ZMQ_POLLIN, 0}};
    zmq::poll(items, 1, std::chrono::seconds(30));
    if (!(items[0].revents & ZMQ_POLLIN)) return false;
    zmq::message_t reply;
    if (!socket_.recv(reply, zmq::recv_flags::dontwait)) return false;
    return response.ParseFromArray(reply.data(), static_cast<int>(reply.size()));
  }

 private:
  zmq::socket_t socket_;
};

void run_client(zmq::context_t& context, const std::string& endpoint, int client, int steps,
                Tally& tally) {
  Connection conn(context, endpoint, client);
  const std::uint64_t seed = 1000 + 17 * std::uint64_t(client);
  svc::sim::VectorEnv expected(world(), kCopies, seed, svc::sim::Autoreset::kNextStep);
  expected.reset();
  svc::sim::Random policy(seed);

  std::uint64_t next_id = std::uint64_t(client) << 32;
  svc::v1::Request request;
  svc::v1::Response response;
  auto round_trip = [&](auto fill) {
    request.Clear();
    request.set_request_id(++next_id);
    fill(request);
    if (!conn.call(request, response)) {
      ++tally.lost;
      return false;
    }
    ++tally.replies;
    if (response.request_id() != request.request_id()) {
      ++tally.misrouted;
      return false;
    }
    if (response.has_error()) {
      ++tally.errors;
      std::fprintf(stderr, "client %d: error %s\n", client, response.error().message().c_str());
      return false;
    }
    return true;
  };

  round_trip([](auto& r) { r.mutable_hello()->set_protocol_version(1); });
  std::uint64_t handle = 0;
  if (!round_trip([&](auto& r) {
        auto* make = r.mutable_make();
        make->set_num_copies(kCopies);
        make->set_seed(seed);
        make->mutable_config()->set_height(24);
        make->mutable_config()->set_width(24);
        make->mutable_config()->set_max_steps(150);
      })) {
    return;
  }
  handle = response.make().handle();
  if (!round_trip([&](auto& r) { r.mutable_reset()->set_handle(handle); })) return;

  std::vector<std::uint8_t> actions(kCopies);
  for (int t = 0; t < steps; ++t) {
    for (auto& a : actions) a = static_cast<std::uint8_t>(policy.below(5));
    if (!round_trip([&](auto& r) {
          r.mutable_step()->set_handle(handle);
          r.mutable_step()->set_actions(actions.data(), actions.size());
        })) {
      continue;
    }
    expected.step(actions);
    const auto& batch = response.step().batch();
    bool same = batch.observations().size() == expected.observations().size() &&
                std::memcmp(batch.observations().data(), expected.observations().data(),
                            expected.observations().size()) == 0 &&
                batch.rewards_size() == kCopies;
    for (int i = 0; same && i < kCopies; ++i) {
      same = batch.rewards(i) == expected.rewards()[i] &&
             batch.terminated(i) == bool(expected.terminated()[i]) &&
             batch.truncated(i) == bool(expected.truncated()[i]) &&
             batch.infos().steps(i) == expected.infos()[i].steps;
    }
    if (!same) ++tally.wrong;
  }
  round_trip([&](auto& r) { r.mutable_close()->set_handle(handle); });
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"svc-server under load: concurrent clients, every reply checked"};
  std::string server;
  int clients = 64, steps = 10000;
  app.add_option("--server", server, "svc-server binary")->required();
  app.add_option("--clients", clients)->check(CLI::Range(1, 1024));
  app.add_option("--steps", steps, "step requests per client")->check(CLI::PositiveNumber);
  CLI11_PARSE(app, argc, argv);

  svc::testing::ServerProcess process(server, {"--log-level", "warn"});
  zmq::context_t context(2);
  Tally tally;
  const auto t0 = std::chrono::steady_clock::now();
  std::atomic<int> done{0};
  std::vector<std::thread> threads;
  for (int c = 0; c < clients; ++c) {
    threads.emplace_back([&, c] {
      run_client(context, process.endpoint(), c, steps, tally);
      ++done;
    });
  }
  // Progress every few seconds: a long run should not look hung.
  while (done < clients) {
    for (int i = 0; i < 50 && done < clients; ++i)
      std::this_thread::sleep_for(std::chrono::milliseconds(100));
    if (done < clients) {
      std::printf("  ... %ld replies so far, %d/%d clients done\n", tally.replies.load(),
                  done.load(), clients);
      std::fflush(stdout);
    }
  }
  for (auto& t : threads) t.join();
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const long expected_replies = long(clients) * (steps + 4);
  const int exit_code = process.stop();

  const double step_requests = double(clients) * steps;
  std::printf(
      "load: %d clients x %d steps (%d copies each): %ld replies of %ld, lost %ld, misrouted "
      "%ld, wrong %ld, errors %ld, in %.2f s = %.0f step requests/s, %.0f env steps/s; server "
      "exit %d\n",
      clients, steps, kCopies, tally.replies.load(), expected_replies, tally.lost.load(),
      tally.misrouted.load(), tally.wrong.load(), tally.errors.load(), seconds,
      step_requests / seconds, step_requests * kCopies / seconds, exit_code);
  std::printf(
      "{\"clients\": %d, \"steps\": %d, \"lost\": %ld, \"misrouted\": %ld, \"wrong\": %ld, "
      "\"requests_per_s\": %.0f}\n",
      clients, steps, tally.lost.load(), tally.misrouted.load(), tally.wrong.load(),
      step_requests / seconds);
  const bool ok = tally.lost == 0 && tally.misrouted == 0 && tally.wrong == 0 &&
                  tally.errors == 0 && tally.replies == expected_replies && exit_code == 0;
  return ok ? 0 : 1;
}
