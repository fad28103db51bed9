"""One connection to an svc-server: request ids, deadlines, hello and Lazy Pirate reconnects.

Why it is built this way:

* A DEALER socket, one request in flight: the server answers every request exactly once
  and in order, so matching by ``request_id`` is enough and replies to requests we gave up
  on (after a timeout) are recognised and dropped instead of being taken for the answer to
  a later request.
* Every call has a deadline. The classic complaint about RL environment servers is a
  client that hangs forever when the server dies; here a call returns or raises
  :class:`SvcTimeout` within ``timeout`` seconds, whatever the server does.
* After a timeout the socket is closed (its queue may hold a request the server will
  never answer) and a fresh one is opened on the next call - the ZeroMQ guide's "Lazy
  Pirate" - with the *same* routing id, because the server ties handles to the client's
  identity: a reconnect to the same server keeps its handles, while a restarted server
  says NOT_FOUND for them.
* Hello first, on every fresh socket: a protocol mismatch is a clear error at connect,
  not a garbled step later.
"""

from __future__ import annotations

import itertools
import os
import time
from typing import Any, NamedTuple, Optional, Sequence, Tuple

import zmq

from . import compiled_reader, reply_decoder
from ._proto import PROTOCOL_VERSION, pb
from .batch import DecodedBatch, decode_batch
from .curve import CurveKeys
from .errors import (FailedPreconditionError, InvalidArgumentError, ProtocolError,
                     ProtocolVersionError, SvcError, SvcTimeout, error_from_code)

__all__ = ["Connection", "PendingCall", "DEFAULT_ADDRESS", "CLIENT_NAME"]

DEFAULT_ADDRESS = "tcp://127.0.0.1:5555"
_NOBLOCK = int(zmq.NOBLOCK)  # a plain int: pyzmq's enum member costs a conversion a call
CLIENT_NAME = "svc_client-python 0.1.0"


class PendingCall(NamedTuple):
    """A request sent and not yet answered: Connection.send() -> receive()."""

    request_id: int
    expect: str
    deadline: float
    budget: float


def _code_name(code: int) -> str:
    try:
        return pb.Error.Code.Name(code)
    except ValueError:
        return str(code)


class Connection:
    """A request/reply channel to one server. Not thread-safe: one caller at a time.

    ``timeout`` (seconds) bounds every call, including the hello a fresh socket needs.
    ``connect=True`` says hello at once, so a wrong address or version fails here.
    ``curve``: CurveZMQ keys for a server that requires them (see svc_client.curve).
    """

    def __init__(self, address: str = DEFAULT_ADDRESS, timeout: float = 10.0,
                 client_name: str = CLIENT_NAME, connect: bool = True,
                 context: Optional[zmq.Context] = None,
                 curve: Optional[CurveKeys] = None) -> None:
        if timeout <= 0:
            raise ValueError(f"timeout must be positive seconds, got {timeout}")
        self.address = address
        self.timeout = float(timeout)
        self.client_name = client_name
        self.curve = curve
        # A routing id of our own (not ZeroMQ's) so that it survives reconnects. ZeroMQ
        # reserves ids starting with a zero byte.
        self.routing_id: bytes = b"py-" + os.urandom(12).hex().encode()
        self._context = context or zmq.Context.instance()
        self._socket: Optional[zmq.Socket] = None
        self._receive_timeout = -1  # the socket's ZMQ_RCVTIMEO (ms), set only when it changes
        self._ids = itertools.count(1)
        self._said_hello = False
        self._closed = False
        self._budget = self.timeout
        self._in_flight: Optional[PendingCall] = None
        #: The server's HelloResponse (version, limits) after the last hello.
        self.server_hello: Optional[Any] = None
        #: How many times a socket was dropped after a timeout (for logs and tests).
        self.reconnects = 0
        #: How many late answers to given-up requests were recognised and dropped.
        self.stale_replies = 0
        if connect:
            try:
                self.hello()
            except BaseException:
                self._drop_socket()
                raise

    # -- socket life ----------------------------------------------------------------------

    def _open(self) -> zmq.Socket:
        if self._closed:
            raise SvcError("the connection is closed", code="FAILED_PRECONDITION")
        if self._socket is None:
            sock = self._context.socket(zmq.DEALER)
            sock.setsockopt(zmq.LINGER, 0)
            sock.setsockopt(zmq.ROUTING_ID, self.routing_id)
            if self.curve is not None:
                self.curve.apply(sock)
            try:
                sock.connect(self.address)
            except zmq.ZMQError as e:
                sock.close()
                # ZeroMQ says only "Invalid argument": name what was wrong with what.
                raise InvalidArgumentError(
                    f"cannot connect to {self.address!r}: {e} (expected tcp://HOST:PORT, "
                    "e.g. tcp://127.0.0.1:5555)") from e
            self._socket = sock
            self._receive_timeout = -1  # ZeroMQ's default: ZMQ_RCVTIMEO not set yet
            self._said_hello = False
        return self._socket

    def _drop_socket(self) -> None:
        """Lazy Pirate: forget the socket and whatever is queued in it."""
        if self._socket is not None:
            self._socket.close(linger=0)
            self._socket = None
        self._said_hello = False
        self._in_flight = None  # its answer, if any, went with the socket

    def close(self) -> None:
        """Closes the socket; idempotent. Handles are not closed here (see SvcEnv.close)."""
        self._drop_socket()
        self._closed = True

    @property
    def closed(self) -> bool:
        """True after close()."""
        return self._closed

    # -- requests -------------------------------------------------------------------------

    def hello(self, protocol_version: int = PROTOCOL_VERSION,
              timeout: Optional[float] = None) -> Any:
        """Says hello on the current (or a fresh) socket and checks the server's version.

        ``protocol_version`` other than ours is only for testing a server's refusal.
        """
        self._budget = self.timeout if timeout is None else timeout
        return self._hello(time.monotonic() + self._budget, protocol_version)

    def _hello(self, deadline: float, protocol_version: int = PROTOCOL_VERSION) -> Any:
        request = pb.Request(hello=pb.HelloRequest(protocol_version=protocol_version,
                                                   client_name=self.client_name))
        try:
            reply = self._round_trip(request, "hello", deadline)
        except FailedPreconditionError as exc:
            raise ProtocolVersionError(
                f"the server at {self.address} refused protocol version {protocol_version}: "
                f"{exc.message}", field=exc.field) from exc
        if reply.protocol_version != protocol_version:
            self._drop_socket()
            raise ProtocolVersionError(
                f"the server at {self.address} speaks protocol version "
                f"{reply.protocol_version}, this client speaks {protocol_version}; "
                "use a client and server of the same release")
        self.server_hello = reply
        self._said_hello = True
        return reply

    def call(self, request: Any, expect: str, timeout: Optional[float] = None) -> Any:
        """Sends ``request`` (a pb.Request without id) and returns the ``expect`` result.

        Raises the SvcError subclass of a server Error, SvcTimeout after the deadline
        (the whole call, a needed hello included), ProtocolError for a wrong reply kind.
        """
        return self.receive(self.send(request, expect, timeout))

    def send(self, request: Any, expect: str, timeout: Optional[float] = None) -> "PendingCall":
        """The first half of call(): sends and returns at once; receive() or
        receive_batch() waits for the answer. One request is in flight at a time.

        ``request`` is a pb.Request without id, or a function of the request id returning
        the serialized request (for the step, which svc_client.step_encoder writes itself).
        """
        if self._in_flight is not None:
            raise SvcError(f"{self._in_flight.expect} is still waiting for its reply: receive "
                           f"it (step_wait()) before sending {expect}",
                           code="FAILED_PRECONDITION")
        budget = self.timeout if timeout is None else timeout
        self._budget = budget
        deadline = time.monotonic() + budget
        if not self._said_hello:
            self._hello(deadline)
        return self._send(request, expect, deadline, budget)

    def receive(self, pending: "PendingCall") -> Any:
        """The answer to ``pending`` as its protobuf message (e.g. a pb.MakeResponse)."""
        frame, _, _ = self._receive_frame(pending)
        return self._parse(frame, pending.expect)

    def receive_batch(self, pending: "PendingCall",
                      shape: Sequence[int]) -> Tuple[DecodedBatch, bool]:
        """The answer to a reset or step as arrays (observations of one copy's ``shape``,
        views of the received frame), and ResetResponse.seeds_applied."""
        expected = (reply_decoder.RESPONSE_STEP if pending.expect == "step"
                    else reply_decoder.RESPONSE_RESET)
        frame, (_, which, offset, length), read = self._receive_frame(pending, shape, expected)
        if read is not None:  # the compiled reader read it all
            return read
        if which == expected:
            try:
                fields, seeds_applied = reply_decoder.read_batch_payload(frame, offset, length,
                                                                         shape)
                return DecodedBatch(**fields), seeds_applied
            except reply_decoder.WireFormatError:
                pass  # not the shape the server writes: protobuf reads it (slower, same data)
        answer = self._parse(frame, pending.expect)
        return (decode_batch(answer.batch, shape),
                bool(getattr(answer, "seeds_applied", False)))

    def ping(self, payload: bytes = b"", timeout: Optional[float] = None) -> float:
        """Round-trip time in seconds of a ping that touches no handle."""
        start = time.monotonic()
        reply = self.call(pb.Request(ping=pb.PingRequest(payload=payload)), "ping", timeout)
        if reply.payload != payload:
            raise ProtocolError("the server's ping reply does not echo the payload")
        return time.monotonic() - start

    def _round_trip(self, request: Any, expect: str, deadline: float) -> Any:
        return self.receive(self._send(request, expect, deadline, self._budget))

    def _send(self, request: Any, expect: str, deadline: float, budget: float) -> "PendingCall":
        sock = self._open()
        request_id = next(self._ids)
        if callable(request):
            data = request(request_id)
        else:
            request.request_id = request_id
            data = request.SerializeToString()
        while True:  # a DEALER with a connect()ed endpoint queues; this only waits on HWM
            try:
                sock.send(data, _NOBLOCK)
                break
            except zmq.Again:
                self._wait(sock, zmq.POLLOUT, deadline, expect)
        self._in_flight = PendingCall(request_id, expect, deadline, budget)
        return self._in_flight

    def _receive_frame(self, pending: "PendingCall", shape: Optional[Sequence[int]] = None,
                       expected: int = 0) -> Tuple[Any, reply_decoder.Head,
                                                   Optional[Tuple[DecodedBatch, bool]]]:
        """The frame answering ``pending`` (stale answers to given-up requests dropped), its
        head and, for a batch reply (``shape``, ``expected`` given) the compiled reader
        read whole, its batch and seeds_applied (else None)."""
        if pending is not self._in_flight:
            raise SvcError(f"no {pending.expect} is waiting for its reply",
                           code="FAILED_PRECONDITION")
        self._in_flight = None
        self._budget = pending.budget
        sock = self._open()
        while True:
            frame = self._recv(sock, pending)
            read = None
            reader = compiled_reader.reply_reader
            if shape is not None and reader is not None:
                read = reader(frame, shape, expected)  # head and batch in one call
            if read is not None:
                head, batch = read
            else:
                batch = None
                try:
                    head = reply_decoder.read_head(frame.buffer)
                except reply_decoder.WireFormatError:
                    head = self._head_by_protobuf(frame)
            request_id, which = head[0], head[1]
            if request_id != pending.request_id and not (
                    request_id == 0 and which == reply_decoder.RESPONSE_ERROR):
                self.stale_replies += 1  # the late answer to a request we gave up on
                continue
            return frame, head, batch

    def _head_by_protobuf(self, frame: Any) -> Tuple[int, int, int, int]:
        response = self._parse_response(frame)
        which = response.WhichOneof("payload")
        number = response.DESCRIPTOR.fields_by_name[which].number if which else 0
        return response.request_id, number, 0, 0

    def _parse_response(self, frame: Any) -> Any:
        response = pb.Response()
        try:
            response.ParseFromString(frame.bytes)
        except Exception as exc:  # google.protobuf.message.DecodeError
            self._drop_socket()
            raise ProtocolError(f"the peer at {self.address} sent something that is not "
                                "an svc protocol v1 Response") from exc
        return response

    def _parse(self, frame: Any, expect: str) -> Any:
        response = self._parse_response(frame)
        which = response.WhichOneof("payload")
        if which == "error":
            err = response.error
            raise error_from_code(_code_name(err.code), err.message, err.field)
        if which != expect:
            raise ProtocolError(f"asked for {expect}, the server answered {which}")
        return getattr(response, which)

    def _recv(self, sock: zmq.Socket, pending: "PendingCall") -> Any:
        """The next message's last frame (a REQ-style empty delimiter may precede it), or
        SvcTimeout at the deadline. A blocking receive bounded by ZMQ_RCVTIMEO, not a poll
        and then a receive: one wait, and no poller to build on every round trip. With
        copy=False the frame is the message libzmq received, and its memory is writable:
        the observations are handed out as views of it."""
        remaining = pending.deadline - time.monotonic()
        if remaining > 0:
            timeout = max(1, int(remaining * 1000))
            if timeout != self._receive_timeout:  # most calls wait as long as the last one
                sock.setsockopt(zmq.RCVTIMEO, timeout)
                self._receive_timeout = timeout
            try:
                frame = sock.recv(copy=False)
                while frame.more:  # the rest of a message is there once its first frame is
                    frame = sock.recv(copy=False)
                return frame
            except zmq.Again:
                pass
        self._give_up(pending.expect)

    def _wait(self, sock: zmq.Socket, event: int, deadline: float, what: str) -> None:
        remaining = deadline - time.monotonic()
        if remaining > 0 and sock.poll(max(1, int(remaining * 1000)), event):
            return
        self._give_up(what)

    def _give_up(self, what: str) -> None:
        self._drop_socket()
        self.reconnects += 1
        hint = ("is svc-server running there, and is the server key right?" if self.curve
                else "is svc-server running there?")
        raise SvcTimeout(f"no answer to {what} from {self.address} within "
                         f"{self._budget:g} s; {hint}")

    def __enter__(self) -> "Connection":
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()

    def __del__(self) -> None:
        try:
            self._drop_socket()
        except Exception:  # interpreter shutdown: zmq may already be gone
            pass
