#include "socket_loop.h"

#include <algorithm>
#include <cerrno>
#include <string>
#include <utility>

#include "reply_message.h"
#include "svc/daemon/request_cost.h"

namespace svc::daemon {
namespace {

using namespace std::chrono_literals;

// What one client may have waiting behind a slow request: replies to all of them leave in
// one burst once it is done, and ZeroMQ drops what passes its send high-water mark (1000
// messages a client), so at most 500 are served and 500 more refused; beyond that, requests
// are dropped, as ZeroMQ itself drops what passes its receive high-water mark.
constexpr std::size_t kMaxHeldRequests = 500;
constexpr std::size_t kMaxHeldMessages = 1000;

}  // namespace

SocketLoop::SocketLoop(zmq::socket_t& router, ServerCore& core, int workers,
                       std::shared_ptr<spdlog::logger> log)
    : router_(router), core_(core), log_(std::move(log)), workers_(core, workers) {}

void SocketLoop::run(const volatile std::sig_atomic_t& stop) {
  // Reaping is checked often enough that a handle outlives its timeout by at most ~10 %.
  const auto housekeeping_every = std::chrono::milliseconds(
      std::clamp<std::int64_t>(std::int64_t{core_.limits().idle_timeout_s} * 100, 100, 1000));
  auto next_housekeeping = Clock::now() + housekeeping_every;
  router_.set(zmq::sockopt::rcvtimeo, static_cast<int>(housekeeping_every.count()));
  while (!stop) {
    try {
      const auto now = Clock::now();
      if (now >= next_housekeeping) {
        if (!housekeeping_posted_) {
          workers_.post_housekeeping();
          housekeeping_posted_ = true;
          ++in_progress_;
        }
        next_housekeeping = now + housekeeping_every;
      }
      Incoming in;
      if (in_progress_ == 0) {
        // Nothing with the workers: blocking receives (bounded by ZMQ_RCVTIMEO), each as
        // cheap as a bare recv; a poll first would cost system calls on every round trip. A
        // bounded burst, so that the housekeeping timer and signals are still looked at.
        for (int burst = 0; burst < 256 && !stop && in_progress_ == 0 &&
                            Clock::now() < next_housekeeping && receive(in, true);
             ++burst) {
          arrive(std::move(in));
        }
        continue;
      }
      zmq::pollitem_t items[] = {{router_.handle(), 0, ZMQ_POLLIN, 0},
                                 {nullptr, workers_.notify_fd(), ZMQ_POLLIN, 0}};
      const auto timeout =
          std::max(1ms, std::chrono::ceil<std::chrono::milliseconds>(next_housekeeping - now));
      zmq::poll(items, 2, timeout);
      if (items[1].revents & ZMQ_POLLIN) collect();
      if (!(items[0].revents & ZMQ_POLLIN)) continue;
      // A bounded burst of what came, so that finished jobs are still collected under load.
      for (int burst = 0; burst < 256 && !stop && receive(in, false); ++burst) {
        arrive(std::move(in));
      }
    } catch (const zmq::error_t& e) {
      if (e.num() != EINTR) throw;
    }
  }
  // Finish the requests in hand; those still waiting for their turn are left unanswered, as
  // are those ZeroMQ has not handed over yet.
  stopping_ = true;
  workers_.stop();
  collect();
}

bool SocketLoop::receive(Incoming& in, bool wait) {
  in.frames.clear();
  for (;;) {
    zmq::message_t frame;
    // The frames of one message arrive together: only the first may need a wait.
    const auto flags =
        wait && in.frames.empty() ? zmq::recv_flags::none : zmq::recv_flags::dontwait;
    if (!router_.recv(frame, flags)) return !in.frames.empty();
    const bool more = frame.more();
    in.frames.push_back(std::move(frame));
    if (!more) return true;
  }
}

void SocketLoop::arrive(Incoming in) {
  if (in.frames.size() < 2) return;  // no payload: nothing to answer
  const std::string_view client = in.client();
  if (!queues_.busy(client)) {
    dispatch(in);
    return;
  }
  const std::size_t held = queues_.held(client);
  if (held >= kMaxHeldMessages) {
    if (queues_.drop(client) == 1) {
      log_->warn("dropping requests of {}: {} are waiting behind a slow one", client_tag(client),
                 held);
    }
    return;
  }
  if (held >= kMaxHeldRequests ||
      queues_.held_bytes(client) + in.frames.back().size() > 2 * core_.limits().max_message_bytes) {
    in.overflowed = true;
    in.request_id = ServerCore::request_id_of(in.payload());
    in.frames.back() = zmq::message_t();  // its bytes are not needed to refuse it
  }
  queues_.hold(client, std::move(in));
}

bool SocketLoop::dispatch(Incoming& in) {
  const std::string_view client = in.client();
  if (in.payload_frames() != 1) {
    core_.refuse(
        client, v1::Error::INVALID_ARGUMENT,
        "expected one Request per message, got " + std::to_string(in.payload_frames()) + " frames",
        reply_);
  } else if (in.overflowed) {
    core_.refuse(client, v1::Error::RESOURCE_EXHAUSTED,
                 "this client already has " + std::to_string(kMaxHeldRequests) +
                     " requests (or twice the largest message in bytes) waiting behind a slow "
                     "one; wait for replies before sending more",
                 reply_, in.request_id);
  } else if (!ServerCore::parse(in.payload(), request_)) {
    core_.refuse(client, v1::Error::INVALID_ARGUMENT, ServerCore::unreadable(in.payload().size()),
                 reply_);
  } else if (const std::uint64_t cost = core_.cost_ns(client, request_); cost <= kQuickRequestNs) {
    core_.serve(client, request_, reply_);
  } else {
    log_->debug("{} {} of {} to a worker (about {:.1f} ms)", kind_name(request_),
                request_.request_id(), client_tag(client), cost / 1e6);
    auto request = std::make_unique<v1::Request>();
    request->Swap(&request_);
    queues_.start(client);
    workers_.post({std::move(in), std::move(request)});
    ++in_progress_;
    return true;
  }
  send(in, reply_);
  return false;
}

void SocketLoop::collect() {
  done_.clear();
  workers_.take_done(done_);
  for (RequestWorkers::Done& done : done_) {
    --in_progress_;
    if (done.incoming.frames.empty()) {
      housekeeping_posted_ = false;
      continue;
    }
    send(done.incoming, done.reply);
    if (!stopping_) finish(done.incoming);
  }
  done_.clear();
}

void SocketLoop::finish(Incoming& done) {
  // The client's held requests, in order, until one goes to a worker again.
  Incoming next;
  while (queues_.finish(done.client(), next)) {
    if (dispatch(next)) break;
  }
}

void SocketLoop::send(const Incoming& in, Reply& reply) {
  zmq::message_t payload = to_message(core_, in.client(), reply);
  send(in, payload);
}

void SocketLoop::send(const Incoming& in, zmq::message_t& payload) {
  // A client that went away or stopped reading loses its reply; the server never blocks on
  // it. The routing id is copied: `in` still names the client afterwards.
  router_.send(zmq::buffer(in.frames[0].data(), in.frames[0].size()),
               zmq::send_flags::sndmore | zmq::send_flags::dontwait);
  if (in.has_delimiter()) {
    router_.send(zmq::message_t(), zmq::send_flags::sndmore | zmq::send_flags::dontwait);
  }
  router_.send(payload, zmq::send_flags::dontwait);
}

}  // namespace svc::daemon
