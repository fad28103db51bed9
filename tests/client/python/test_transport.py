"""The connection's guarantees, against a scripted fake peer and a dead endpoint.

These are the client-side behaviours a real server cannot be made to show on demand: a
late answer to a request the client gave up on, a server of another protocol version,
garbage on the wire. No svc-server is needed.
"""

from __future__ import annotations

import time
import unittest
from typing import Any, List

from svc_client import (Connection, InvalidArgumentError, ProtocolError, ProtocolVersionError,
                        SvcEnv, SvcError, SvcTimeout, SvcVectorEnv)
from svc_client._proto import pb

from svc_testing import FakePeer, dead_address, hello_reply

MARGIN = 0.5  # seconds of slack on a deadline for a loaded CI machine


def ping_reply(request: Any, request_id: int | None = None) -> Any:
    return pb.Response(request_id=request.request_id if request_id is None else request_id,
                       ping=pb.PingResponse(payload=request.ping.payload))


class DeadlineTest(unittest.TestCase):
    def test_connect_to_dead_endpoint_times_out_within_deadline(self) -> None:
        start = time.monotonic()
        with self.assertRaises(SvcTimeout) as caught:
            Connection(dead_address(), timeout=0.5)
        elapsed = time.monotonic() - start
        self.assertGreaterEqual(elapsed, 0.45)
        self.assertLess(elapsed, 0.5 + MARGIN)
        self.assertEqual(caught.exception.code, "DEADLINE_EXCEEDED")
        self.assertIsInstance(caught.exception, TimeoutError)

    def test_env_against_dead_endpoint_raises_svc_timeout(self) -> None:
        for make in (lambda a: SvcEnv(a, timeout=0.4), lambda a: SvcVectorEnv(a, 2, timeout=0.4)):
            start = time.monotonic()
            with self.assertRaises(SvcTimeout):
                make(dead_address())
            self.assertLess(time.monotonic() - start, 0.4 + MARGIN)

    def test_silent_peer_times_out_and_next_call_reconnects_with_same_identity(self) -> None:
        answered: List[int] = []

        def handler(request: Any) -> List[Any]:
            kind = request.WhichOneof("payload")
            if kind == "hello":
                return [hello_reply(request)]
            if kind == "ping" and request.ping.payload == b"ignored":
                return []  # this one the server never answers
            answered.append(request.request_id)
            return [ping_reply(request)]

        with FakePeer(handler) as peer, Connection(peer.address, timeout=0.5) as conn:
            start = time.monotonic()
            with self.assertRaises(SvcTimeout):
                conn.ping(b"ignored")
            self.assertLess(time.monotonic() - start, 0.5 + MARGIN)
            conn.ping(b"after")
            kinds = [r.WhichOneof("payload") for _, r in peer.received]
            self.assertEqual(kinds, ["hello", "ping", "hello", "ping"],
                             "a fresh socket must say hello again before its first request")
            identities = {identity for identity, _ in peer.received}
            self.assertEqual(identities, {conn.routing_id},
                             "the fresh socket must keep the routing id (handles are tied to it)")
            self.assertEqual(conn.reconnects, 1)

    def test_malformed_address_is_an_invalid_argument_naming_it(self) -> None:
        for address in ("garbage", "tcp://127.0.0.1"):
            with self.assertRaises(InvalidArgumentError) as caught:
                Connection(address, timeout=0.5)
            self.assertIn(repr(address), str(caught.exception))
            self.assertIn("tcp://HOST:PORT", str(caught.exception))

    def test_bad_timeout_is_rejected(self) -> None:
        with self.assertRaises(ValueError):
            Connection(dead_address(), timeout=0, connect=False)


class RepliesTest(unittest.TestCase):
    def test_stale_replies_are_dropped(self) -> None:
        def handler(request: Any) -> List[Any]:
            if request.WhichOneof("payload") == "hello":
                return [hello_reply(request)]
            # First the late answer to an earlier request, with other content, then ours.
            stale = pb.Response(request_id=request.request_id - 1,
                                ping=pb.PingResponse(payload=b"stale"))
            return [stale, ping_reply(request)]

        with FakePeer(handler) as peer, Connection(peer.address, timeout=2.0) as conn:
            for payload in (b"one", b"two", b"three"):
                reply = conn.call(pb.Request(ping=pb.PingRequest(payload=payload)), "ping")
                self.assertEqual(reply.payload, payload)

    def test_server_error_becomes_typed_exception_with_code_and_field(self) -> None:
        def handler(request: Any) -> List[Any]:
            if request.WhichOneof("payload") == "hello":
                return [hello_reply(request)]
            return [pb.Response(request_id=request.request_id, error=pb.Error(
                code=pb.Error.INVALID_ARGUMENT, message="height 3 is below 8",
                field="config.height"))]

        with FakePeer(handler) as peer, Connection(peer.address, timeout=2.0) as conn:
            with self.assertRaises(InvalidArgumentError) as caught:
                conn.ping(b"x")
        err = caught.exception
        self.assertEqual((err.code, err.field), ("INVALID_ARGUMENT", "config.height"))
        self.assertIn("height 3 is below 8", str(err))
        self.assertIsInstance(err, ValueError)

    def test_garbage_reply_is_a_protocol_error_not_a_crash(self) -> None:
        def handler(request: Any) -> List[Any]:
            if request.WhichOneof("payload") == "hello":
                return [hello_reply(request)]
            return [b"\xff\xff\xff not protobuf"]

        with FakePeer(handler) as peer, Connection(peer.address, timeout=2.0) as conn:
            with self.assertRaises(ProtocolError):
                conn.ping(b"x")

    def test_wrong_reply_kind_is_a_protocol_error(self) -> None:
        def handler(request: Any) -> List[Any]:
            if request.WhichOneof("payload") == "hello":
                return [hello_reply(request)]
            return [pb.Response(request_id=request.request_id, close=pb.CloseResponse())]

        with FakePeer(handler) as peer, Connection(peer.address, timeout=2.0) as conn:
            with self.assertRaises(ProtocolError):
                conn.ping(b"x")


class VersionTest(unittest.TestCase):
    def test_server_of_another_version_fails_at_connect(self) -> None:
        with FakePeer(lambda r: [hello_reply(r, version=2)]) as peer:
            with self.assertRaises(ProtocolVersionError) as caught:
                Connection(peer.address, timeout=2.0)
            with self.assertRaises(ProtocolVersionError):
                SvcEnv(peer.address, timeout=2.0)
        message = str(caught.exception)
        self.assertIn("version 2", message)
        self.assertIn("speaks 1", message)
        self.assertEqual(caught.exception.code, "FAILED_PRECONDITION")

    def test_server_refusing_our_version_fails_at_connect(self) -> None:
        def handler(request: Any) -> List[Any]:
            return [pb.Response(request_id=request.request_id, error=pb.Error(
                code=pb.Error.FAILED_PRECONDITION, message="server speaks 7, client 1"))]

        with FakePeer(handler) as peer:
            with self.assertRaises(ProtocolVersionError) as caught:
                Connection(peer.address, timeout=2.0)
        self.assertIn("server speaks 7", str(caught.exception))
        self.assertIsInstance(caught.exception, SvcError)


if __name__ == "__main__":
    unittest.main()
