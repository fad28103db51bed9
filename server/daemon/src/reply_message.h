// A Reply written into the ZeroMQ message that carries it. Should the message not fit in
// memory (a huge render), the client gets RESOURCE_EXHAUSTED instead.
#pragma once

#include <string_view>
#include <zmq.hpp>

#include "svc/daemon/reply.h"
#include "svc/daemon/server_core.h"

namespace svc::daemon {

// Leaves `reply` cleared: its handle may go, the observations are in the message.
zmq::message_t to_message(ServerCore& core, std::string_view client, Reply& reply);

}  // namespace svc::daemon
