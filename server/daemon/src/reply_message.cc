#include "svc/daemon/reply_message.h"

#include <new>

namespace svc::daemon {

zmq::message_t to_message(ServerCore& core, std::string_view client, Reply& reply) {
  zmq::message_t message;
  try {
    message.rebuild(reply.size());
    reply.write(static_cast<std::uint8_t*>(message.data()));
  } catch (const std::bad_alloc&) {
    core.refuse(client, v1::Error::RESOURCE_EXHAUSTED,
                "the server ran out of memory writing the reply; ask for less at once", reply,
                reply.response().request_id());
    message.rebuild(reply.size());
    reply.write(static_cast<std::uint8_t*>(message.data()));
  }
  reply.clear();
  return message;
}

}  // namespace svc::daemon
