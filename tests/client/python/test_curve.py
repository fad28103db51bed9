"""CurveZMQ on the client: key files as svc-server writes them, and encrypted calls."""

from __future__ import annotations

import os
import tempfile
import time
import unittest
from typing import Any, List

import zmq

from svc_client import Connection, CurveKeys, SvcTimeout
from svc_client._proto import pb
from svc_client.curve import is_curve_key, read_key_pair, read_public_key

from svc_testing import FakePeer, hello_reply


def echo(request: Any) -> List[Any]:
    if request.WhichOneof("payload") == "hello":
        return [hello_reply(request)]
    return [pb.Response(request_id=request.request_id,
                        ping=pb.PingResponse(payload=request.ping.payload))]


class KeyFilesTest(unittest.TestCase):
    def setUp(self) -> None:
        self.tmp = tempfile.TemporaryDirectory()
        self.addCleanup(self.tmp.cleanup)

    def write(self, name: str, text: str) -> str:
        path = os.path.join(self.tmp.name, name)
        with open(path, "w", encoding="ascii") as f:
            f.write(text)
        return path

    def test_reads_the_key_pair_and_public_key_formats(self) -> None:
        public, secret = (k.decode() for k in zmq.curve_keypair())
        server_public, _ = (k.decode() for k in zmq.curve_keypair())
        key = self.write("me.key", f"public {public}\nsecret {secret}\n")
        pub = self.write("server.pub", f"# the server\n{server_public}\n")
        self.assertEqual(read_key_pair(key), (public, secret))
        self.assertEqual(read_public_key(pub), server_public)
        keys = CurveKeys.from_files(pub, key)
        self.assertEqual((keys.server_public, keys.public, keys.secret),
                         (server_public, public, secret))
        self.assertNotIn(secret, repr(keys), "the secret key is never printed")

    def test_malformed_files_name_the_file_and_line(self) -> None:
        public, _ = (k.decode() for k in zmq.curve_keypair())
        bad_pair = self.write("bad.key", f"public {public}\nsecret tooshort\n")
        with self.assertRaisesRegex(ValueError, r"bad\.key:2"):
            read_key_pair(bad_pair)
        half = self.write("half.key", f"public {public}\n")
        with self.assertRaisesRegex(ValueError, r"half\.key.*secret"):
            read_key_pair(half)
        bad_pub = self.write("bad.pub", "not a key\n")
        with self.assertRaisesRegex(ValueError, r"bad\.pub:1"):
            read_public_key(bad_pub)

    def test_keys_are_checked(self) -> None:
        self.assertTrue(is_curve_key(zmq.curve_keypair()[0].decode()))
        self.assertFalse(is_curve_key("x" * 39))
        with self.assertRaises(ValueError):
            CurveKeys("short", "short", "short")


class EncryptedCallsTest(unittest.TestCase):
    def test_calls_go_through_with_the_servers_key(self) -> None:
        server_public, server_secret = zmq.curve_keypair()
        with FakePeer(echo, curve_secret=server_secret) as peer:
            keys = CurveKeys.generate(server_public.decode())
            with Connection(peer.address, timeout=2.0, curve=keys) as conn:
                conn.ping(b"secret payload")

    def test_wrong_server_key_is_a_timeout_that_says_so(self) -> None:
        _, server_secret = zmq.curve_keypair()
        other_public, _ = zmq.curve_keypair()
        with FakePeer(echo, curve_secret=server_secret) as peer:
            keys = CurveKeys.generate(other_public.decode())
            start = time.monotonic()
            with self.assertRaises(SvcTimeout) as caught:
                Connection(peer.address, timeout=0.5, curve=keys)
            self.assertLess(time.monotonic() - start, 1.0)
            self.assertIn("server key", str(caught.exception))
            self.assertEqual(peer.received, [], "no request got through")

    def test_plaintext_client_cannot_talk_to_a_curve_server(self) -> None:
        _, server_secret = zmq.curve_keypair()
        with FakePeer(echo, curve_secret=server_secret) as peer:
            with self.assertRaises(SvcTimeout):
                Connection(peer.address, timeout=0.5)


if __name__ == "__main__":
    unittest.main()
