// wire_bench: what the wire costs. (a) the floor: a bare ZeroMQ DEALER/ROUTER ping-pong with
// the reply size of one step; (b) one environment stepped in lock-step; (c) batches of N
// copies a request; (d) the server's resident memory holding 4096 copies of 100 x 100;
// (e) head-of-line blocking: a light client's latency beside heavy ones (head_of_line.h);
// (f) what --metrics costs: the same steps against a server without it and one with it,
// scraped ten times a second meanwhile.
// Every loop is bounded by time and count. Readable lines, then one JSON object.
//   wire_bench [--scenario all|throughput|hol|metrics] [--server BINARY] [svc-server flags...]
// (--server measures another build's server, e.g. for a before/after table.)
#include <signal.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <string>
#include <thread>
#include <tuple>
#include <vector>
#include <zmq.hpp>

#include "head_of_line.h"
#include "http_get.h"
#include "moves.h"
#include "server_process.h"
#include "svc/client/client.h"

namespace {

namespace v1 = svc::v1;
using Clock = std::chrono::steady_clock;
using namespace std::chrono_literals;

// Best of a few short windows: other work on the machine only ever slows a window down, so
// the best one is the closest to what the code itself can do.
constexpr auto kWindow = 400ms;
constexpr int kWindows = 4;

// Round trips per second of `round` over one window.
template <typename F>
double window_rate(F& round) {
  const auto start = Clock::now();
  long n = 0;
  while (Clock::now() - start < kWindow && n < 50'000'000) {
    for (int i = 0; i < 16; ++i) round();
    n += 16;
  }
  return double(n) / std::chrono::duration<double>(Clock::now() - start).count();
}

template <typename F>
double per_second(F&& round, int warmup = 200) {
  for (int i = 0; i < warmup; ++i) round();
  double best = 0;
  for (int w = 0; w < kWindows; ++w) best = std::max(best, window_rate(round));
  return best;
}

// Two measurements whose ratio matters, their windows taken in turn so that a change in the
// machine's load hits both alike.
template <typename A, typename B>
std::pair<double, double> per_second_interleaved(A&& a, B&& b, int warmup = 100,
                                                 int windows = kWindows) {
  for (int i = 0; i < warmup; ++i) a(), b();
  double best_a = 0, best_b = 0;
  for (int w = 0; w < windows; ++w) {
    best_a = std::max(best_a, window_rate(a));
    best_b = std::max(best_b, window_rate(b));
  }
  return {best_a, best_b};
}

// The floor's far end, run as its own process like the server: a ROUTER answering every
// message with `reply_size` bytes until it gets an empty message.
int floor_echo(std::size_t reply_size, const std::string& endpoint_file) {
  prctl(PR_SET_PDEATHSIG, SIGKILL);
  zmq::context_t context(1);
  zmq::socket_t router(context, zmq::socket_type::router);
  router.set(zmq::sockopt::linger, 0);
  router.bind("tcp://127.0.0.1:*");
  {
    std::ofstream(endpoint_file + ".tmp") << router.get(zmq::sockopt::last_endpoint);
    std::rename((endpoint_file + ".tmp").c_str(), endpoint_file.c_str());
  }
  const std::string reply(reply_size, 'r');
  zmq::message_t id, body;
  zmq::pollitem_t items[] = {{router.handle(), 0, ZMQ_POLLIN, 0}};
  // Bounded: at most 10 minutes, should the parent never say stop.
  const auto give_up = Clock::now() + 600s;
  while (Clock::now() < give_up) {
    zmq::poll(items, 1, 100ms);
    while (router.recv(id, zmq::recv_flags::dontwait)) {
      (void)router.recv(body);
      if (body.size() == 0) return 0;
      router.send(id, zmq::send_flags::sndmore);
      router.send(zmq::buffer(reply));
    }
  }
  return 0;
}

// The floor: round trips of `request_size` bytes answered with `reply_size` bytes by a
// bare ROUTER in another process.
class FloorEcho {
 public:
  FloorEcho(std::size_t request_size, std::size_t reply_size)
      : request_(request_size, 'q'), dealer_(context_, zmq::socket_type::dealer) {
    char dir[] = "/tmp/svc-wire-bench-XXXXXX";
    if (!mkdtemp(dir)) throw std::runtime_error("mkdtemp failed");
    dir_ = dir;
    const std::string endpoint_file = dir_ + "/endpoint";
    child_ = fork();
    if (child_ == 0) {
      execl("/proc/self/exe", "wire_bench", "--floor-echo", std::to_string(reply_size).c_str(),
            endpoint_file.c_str(), static_cast<char*>(nullptr));
      _exit(127);
    }
    std::string endpoint;
    for (int i = 0; i < 2000 && endpoint.empty(); ++i) {
      std::this_thread::sleep_for(5ms);
      std::ifstream(endpoint_file) >> endpoint;
    }
    if (endpoint.empty()) throw std::runtime_error("the floor's echo process did not start");
    dealer_.set(zmq::sockopt::linger, 200);
    dealer_.connect(endpoint);
  }
  ~FloorEcho() {
    dealer_.send(zmq::message_t(), zmq::send_flags::dontwait);  // "stop"
    kill(child_, SIGTERM);
    waitpid(child_, nullptr, 0);
    std::filesystem::remove_all(dir_);
  }
  pid_t pid() const { return child_; }
  void operator()() {
    dealer_.send(zmq::buffer(request_));
    (void)dealer_.recv(reply_);
  }

 private:
  std::string request_;
  zmq::context_t context_{1};
  zmq::socket_t dealer_;
  zmq::message_t reply_;
  std::string dir_;
  pid_t child_ = -1;
};

// The 1-, 5- and 15-minute load averages: figures from a shared machine need them beside.
std::string load_average() {
  std::ifstream in("/proc/loadavg");
  double a = 0, b = 0, c = 0;
  in >> a >> b >> c;
  char text[64];
  std::snprintf(text, sizeof text, "%.2f %.2f %.2f", a, b, c);
  return text;
}

// CPU time the threads of process `pid` have had, in ns (/proc/PID/task/*/schedstat): what
// a request costs, whatever else the machine runs meanwhile.
std::uint64_t cpu_ns(pid_t pid) {
  std::uint64_t total = 0;
  for (const auto& task :
       std::filesystem::directory_iterator("/proc/" + std::to_string(pid) + "/task")) {
    std::ifstream in(task.path() / "schedstat");
    std::uint64_t ns = 0;
    if (in >> ns) total += ns;
  }
  return total;
}

// CPU µs a round of `round` costs the process `far` and this one, over `n` rounds.
template <typename F>
std::pair<double, double> cpu_per_round(pid_t far, F&& round, int n) {
  const std::uint64_t far0 = cpu_ns(far), self0 = cpu_ns(getpid());
  for (int i = 0; i < n; ++i) round();
  return {(cpu_ns(far) - far0) / 1e3 / n, (cpu_ns(getpid()) - self0) / 1e3 / n};
}

long rss_kib(pid_t pid) {
  std::ifstream status("/proc/" + std::to_string(pid) + "/status");
  std::string line;
  while (std::getline(status, line)) {
    if (line.rfind("VmRSS:", 0) == 0) return std::stol(line.substr(6));
  }
  return -1;
}

// Steps per second against a server without --metrics and one with it, their windows taken
// in turn, while a thread scrapes the second far more often than Prometheus would.
struct MetricsCost {
  int copies = 0;
  double off = 0, on = 0;
  long scrapes = 0;
};

std::vector<MetricsCost> measure_metrics_cost(const std::string& binary,
                                              const std::vector<std::string>& args) {
  std::vector<std::string> with = args;
  with.insert(with.end(), {"--metrics", "127.0.0.1:0"});
  svc::testing::ServerProcess off(binary, args), on(binary, with);
  svc::Client a(off.endpoint()), b(on.endpoint());
  std::atomic<bool> stop{false};
  std::atomic<long> scrapes{0};
  std::thread scraper([&] {
    while (!stop) {
      if (svc::testing::http_get(on.metrics_address()).status == 200) ++scrapes;
      std::this_thread::sleep_for(100ms);
    }
  });
  v1::EnvConfig bump;
  bump.set_collision(v1::COLLISION_BUMP);
  std::vector<MetricsCost> costs;
  std::uint32_t state = 3;
  for (int n : {1, 256}) {
    const auto ha = a.make(bump, n, 100).handle, hb = b.make(bump, n, 100).handle;
    a.reset(ha);
    b.reset(hb);
    const auto actions = svc::bench::move_cycle(n, state, 8);
    svc::Batch batch_a, batch_b;
    int ka = 0, kb = 0;
    const long scrapes_before = scrapes;
    const auto [off_rate, on_rate] =
        per_second_interleaved([&] { a.step(ha, actions[ka++ & 7], batch_a); },
                               [&] { b.step(hb, actions[kb++ & 7], batch_b); }, 100, 3 * kWindows);
    costs.push_back({n, off_rate * n, on_rate * n, scrapes - scrapes_before});
    a.close(ha);
    b.close(hb);
  }
  stop = true;
  scraper.join();
  return costs;
}

void print_latency_json(const char* name, const svc::bench::Latency& l) {
  std::printf(", \"%s_p50_ms\": %.3f, \"%s_p99_ms\": %.3f, \"%s_max_ms\": %.3f", name, l.p50_ms,
              name, l.p99_ms, name, l.max_ms);
}

}  // namespace

int main(int argc, char** argv) {
  if (argc == 4 && std::string(argv[1]) == "--floor-echo") {
    return floor_echo(std::stoul(argv[2]), argv[3]);
  }
  std::string scenario = "all", binary = SVC_SERVER_BINARY;
  // Any other arguments go to the server, e.g. --threads 1.
  std::vector<std::string> server_args = {"--log-level", "warn", "--max-copies-total", "8192"};
  for (int i = 1; i < argc; ++i) {
    if (std::string(argv[i]) == "--scenario" && i + 1 < argc) {
      scenario = argv[++i];
    } else if (std::string(argv[i]) == "--server" && i + 1 < argc) {
      binary = argv[++i];
    } else {
      server_args.emplace_back(argv[i]);
    }
  }
  if (scenario != "all" && scenario != "throughput" && scenario != "hol" && scenario != "metrics") {
    std::fprintf(stderr, "wire_bench: --scenario is all, throughput, hol or metrics, not %s\n",
                 scenario.c_str());
    return 2;
  }
  const bool throughput = scenario == "all" || scenario == "throughput",
             head_of_line = scenario == "all" || scenario == "hol",
             metrics = scenario == "all" || scenario == "metrics";
  svc::testing::ServerProcess server(binary, server_args);
  svc::Client client(server.endpoint());
  std::printf("svc wire_bench against %s (svc-server %s, pid %d), load average %s\n",
              server.endpoint().c_str(), client.hello().server_version().c_str(), int(server.pid()),
              load_average().c_str());
  double floor = 0, lockstep = 0, floor_256 = 0, over_floor_256 = 0;
  std::pair<double, double> cpu_256, cpu_floor_256;  // µs a request: far end, this process
  std::vector<std::pair<int, double>> batched;
  long rss_before = 0, rss_4096 = 0;
  if (throughput) {
    const v1::EnvConfig config;  // the defaults: 100 x 100, 4 x 11 x 11 grey frames
    v1::EnvConfig bump;
    bump.set_collision(v1::COLLISION_BUMP);  // long episodes: steps, not resets, are measured

    // The size of one step's exchange, for the floor.
    const auto single = client.make(bump, 1, 1).handle;
    client.reset(single);
    v1::Request probe;
    probe.mutable_step()->set_handle(single);
    probe.mutable_step()->set_actions(std::string(1, '\0'));
    const v1::Response probe_reply = client.call(probe);
    probe.set_request_id(1);
    const std::size_t request_size = probe.ByteSizeLong();
    const std::size_t reply_size = probe_reply.ByteSizeLong();

    svc::Batch batch;  // reused: the client's allocation-free path
    std::uint32_t state = 1;
    const auto one_actions = svc::bench::move_cycle(1, state, 8);
    int j = 0;
    FloorEcho echo(request_size, reply_size);
    std::tie(floor, lockstep) =
        per_second_interleaved(echo, [&] { client.step(single, one_actions[j++ & 7], batch); });
    std::printf(
        "(a) floor: bare ZeroMQ DEALER/ROUTER, %zu B request, %zu B reply: %.0f round trips/s"
        " (%.1f us)\n",
        request_size, reply_size, floor, 1e6 / floor);
    std::printf("(b) lock-step, 1 env: %.0f steps/s (%.2f x floor)\n", lockstep, lockstep / floor);
    client.close(single);

    std::size_t reply_256 = 0;
    for (int n : {1, 16, 64, 256, 1024}) {
      const auto h = client.make(bump, n, 100).handle;
      client.reset(h);
      const auto actions = svc::bench::move_cycle(n, state, 8);
      int k = 0;
      double requests = 0;
      if (n == 256) {
        v1::Request step;
        step.set_request_id(1);
        step.mutable_step()->set_handle(h);
        step.mutable_step()->set_actions(std::string(n, '\0'));
        const std::size_t reply = client.call(step).ByteSizeLong();
        FloorEcho echo_256(step.ByteSizeLong(), reply);
        // The headline ratio: more windows, so that a loaded machine's noise averages out.
        std::tie(floor_256, requests) = per_second_interleaved(
            echo_256, [&] { client.step(h, actions[k++ & 7], batch); }, 20, 3 * kWindows);
        reply_256 = reply;
        over_floor_256 = requests / floor_256;
        cpu_floor_256 = cpu_per_round(echo_256.pid(), echo_256, 2000);
        cpu_256 = cpu_per_round(
            server.pid(), [&] { client.step(h, actions[k++ & 7], batch); }, 2000);
      } else {
        requests = per_second([&] { client.step(h, actions[k++ & 7], batch); }, 20);
      }
      batched.emplace_back(n, requests * n);
      std::printf("(c) batched, %4d copies/request: %10.0f env steps/s (%8.0f requests/s)\n", n,
                  requests * n, requests);
      if (n == 256) {
        std::printf("    floor at that reply size (%zu B): %.0f round trips/s (%.2f x)\n",
                    reply_256, floor_256, over_floor_256);
        std::printf(
            "    CPU a request: server %.1f us + client %.1f us; the floor's: echo %.1f us + "
            "dealer %.1f us\n",
            cpu_256.first, cpu_256.second, cpu_floor_256.first, cpu_floor_256.second);
      }
      client.close(h);
    }

    // A fresh server, so that memory kept from the phases above does not count.
    svc::testing::ServerProcess fresh(binary, {"--log-level", "warn"});
    svc::Client fresh_client(fresh.endpoint());
    fresh_client.hello();
    rss_before = rss_kib(fresh.pid());
    const auto big = fresh_client.make(config, 4096, 7).handle;
    fresh_client.reset(big);
    fresh_client.step(big, svc::bench::random_moves(4096, state));
    rss_4096 = rss_kib(fresh.pid());
    std::printf("(d) server RSS: %.1f MiB idle, %.1f MiB with 4096 copies of 100x100\n",
                rss_before / 1024.0, rss_4096 / 1024.0);
    fresh_client.close(big);
  }
  svc::bench::HeadOfLine hol;
  if (head_of_line) hol = svc::bench::measure_head_of_line(server.endpoint(), {});
  std::vector<MetricsCost> metrics_cost;
  if (metrics) {
    metrics_cost = measure_metrics_cost(binary, server_args);
    for (const MetricsCost& m : metrics_cost) {
      std::printf(
          "(f) --metrics, %3d copies/request: %.0f env steps/s without, %.0f with (%.3f x), "
          "%ld scrapes meanwhile\n",
          m.copies, m.off, m.on, m.on / m.off, m.scrapes);
    }
  }
  std::printf("load average %s\n", load_average().c_str());

  std::printf("{\"load_average\": \"%s\"", load_average().c_str());
  if (throughput) {
    std::printf(
        ", \"floor_rtt_per_s\": %.0f, \"lockstep_steps_per_s\": %.0f, "
        "\"lockstep_over_floor\": %.3f",
        floor, lockstep, lockstep / floor);
    for (const auto& [n, rate] : batched)
      std::printf(", \"batched_steps_per_s_%d\": %.0f", n, rate);
    std::printf(", \"floor_rtt_per_s_256_copy_reply\": %.0f, \"batched_256_over_floor\": %.3f",
                floor_256, over_floor_256);
    std::printf(
        ", \"cpu_us_256_server\": %.1f, \"cpu_us_256_client\": %.1f, "
        "\"cpu_us_256_floor_echo\": %.1f, \"cpu_us_256_floor_dealer\": %.1f",
        cpu_256.first, cpu_256.second, cpu_floor_256.first, cpu_floor_256.second);
    std::printf(", \"server_rss_mib_idle\": %.1f, \"server_rss_mib_4096_copies\": %.1f",
                rss_before / 1024.0, rss_4096 / 1024.0);
  }
  if (head_of_line) {
    print_latency_json("light_alone", hol.light_alone);
    print_latency_json("light_beside_render", hol.render_loop.light);
    print_latency_json("light_beside_4096", hol.big_steps.light);
    std::printf(", \"render_loops_per_s_alone\": %.3f, \"render_loops_per_s_beside\": %.3f",
                hol.render_loop.alone_per_s, hol.render_loop.beside_per_s);
    std::printf(", \"steps_4096_per_s_alone\": %.0f, \"steps_4096_per_s_beside\": %.0f",
                hol.big_steps.alone_per_s, hol.big_steps.beside_per_s);
  }
  for (const MetricsCost& m : metrics_cost) {
    std::printf(
        ", \"metrics_off_steps_per_s_%d\": %.0f, \"metrics_on_steps_per_s_%d\": %.0f, "
        "\"metrics_on_over_off_%d\": %.3f",
        m.copies, m.off, m.copies, m.on, m.copies, m.on / m.off);
  }
  std::printf("}\n");
  return 0;
}
