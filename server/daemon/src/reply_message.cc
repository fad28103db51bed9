#include "reply_message.h"

#include <cstdlib>
#include <new>

namespace svc::daemon {
namespace {

// The reply's own buffer becomes the message when it has one (ZeroMQ frees it once it is
// sent); otherwise the reply is written into a message of ZeroMQ's.
zmq::message_t message_of(Reply& reply) {
  Reply::Bytes bytes = reply.take();
  if (bytes.data) {
    zmq::message_t message(bytes.data.get(), bytes.size,
                           [](void* data, void*) { std::free(data); });
    bytes.data.release();
    return message;
  }
  zmq::message_t message(bytes.size);  // take() sized the reply
  reply.write(static_cast<std::uint8_t*>(message.data()));
  return message;
}

}  // namespace

zmq::message_t to_message(ServerCore& core, std::string_view client, Reply& reply) {
  zmq::message_t message;
  try {
    message = message_of(reply);
  } catch (const std::bad_alloc&) {
    core.refuse(client, v1::Error::RESOURCE_EXHAUSTED,
                "the server ran out of memory writing the reply; ask for less at once", reply,
                reply.response().request_id());
    message = message_of(reply);
  }
  reply.clear();
  return message;
}

}  // namespace svc::daemon
