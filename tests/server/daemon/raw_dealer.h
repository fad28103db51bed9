// A raw DEALER for tests: sends any frames, returns the reply frames (or none by the
// deadline), without the client library's checks in the way.
#pragma once

#include <catch2/catch.hpp>
#include <chrono>
#include <string>
#include <vector>
#include <zmq.hpp>

#include "svc/v1/svc.pb.h"

namespace svc::testing {

struct RawDealer {
  explicit RawDealer(const std::string& endpoint, zmq::socket_type type = zmq::socket_type::dealer)
      : socket(context, type) {
    socket.set(zmq::sockopt::linger, 0);
    socket.connect(endpoint);
  }
  void send(const std::vector<std::string>& frames) {
    for (std::size_t i = 0; i < frames.size(); ++i) {
      socket.send(zmq::buffer(frames[i]),
                  i + 1 < frames.size() ? zmq::send_flags::sndmore : zmq::send_flags::none);
    }
  }
  std::vector<std::string> receive(std::chrono::milliseconds within = std::chrono::seconds(20)) {
    std::vector<std::string> frames;
    zmq::pollitem_t items[] = {{socket.handle(), 0, ZMQ_POLLIN, 0}};
    zmq::poll(items, 1, within);
    if (!(items[0].revents & ZMQ_POLLIN)) return frames;
    zmq::message_t m;
    do {
      if (!socket.recv(m, zmq::recv_flags::dontwait)) break;
      frames.push_back(m.to_string());
    } while (m.more());
    return frames;
  }
  // The one-frame reply to the next message, parsed; fails the test if none comes.
  v1::Response receive_response(std::chrono::milliseconds within = std::chrono::seconds(20)) {
    const auto frames = receive(within);
    v1::Response response;
    REQUIRE(frames.size() == 1);
    REQUIRE(response.ParseFromString(frames[0]));
    return response;
  }
  v1::Response round_trip(const v1::Request& r) {
    send({r.SerializeAsString()});
    return receive_response();
  }
  zmq::context_t context{1};
  zmq::socket_t socket;
};

}  // namespace svc::testing
