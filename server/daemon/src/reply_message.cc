#include "svc/daemon/reply_message.h"

#include <cstdlib>
#include <new>

namespace svc::daemon {
namespace {

// The reply's own buffer becomes the message: ZeroMQ frees it once it is sent. A small one
// is copied instead, into the message itself, which then needs no allocation of ZeroMQ's.
zmq::message_t adopt(Reply::Bytes bytes) {
  const std::size_t size = bytes.size;
  if (size <= 64) return zmq::message_t(bytes.data.get(), size);
  zmq::message_t message(bytes.data.get(), size, [](void* data, void*) { std::free(data); });
  bytes.data.release();
  return message;
}

}  // namespace

zmq::message_t to_message(ServerCore& core, std::string_view client, Reply& reply) {
  zmq::message_t message;
  try {
    message = adopt(reply.take());
  } catch (const std::bad_alloc&) {
    core.refuse(client, v1::Error::RESOURCE_EXHAUSTED,
                "the server ran out of memory writing the reply; ask for less at once", reply,
                reply.response().request_id());
    message = adopt(reply.take());
  }
  reply.clear();
  return message;
}

}  // namespace svc::daemon
