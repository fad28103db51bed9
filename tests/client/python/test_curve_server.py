"""CurveZMQ end to end: the Python client against a real svc-server that lets in only the
keys it lists."""

from __future__ import annotations

import os
import signal
import subprocess
import tempfile
import time
import unittest

from svc_client import SvcEnv, SvcTimeout
from svc_client.curve import CurveKeys

SMALL = dict(height=12, width=12, collision="bump")


class CurveServerTest(unittest.TestCase):
    def setUp(self) -> None:
        self.dir = tempfile.TemporaryDirectory()
        self.addCleanup(self.dir.cleanup)
        binary = os.environ["SVC_SERVER"]
        path = lambda name: os.path.join(self.dir.name, name)  # noqa: E731
        for who in ("server", "alice"):
            subprocess.run([binary, "keygen", "--out", path(who)], check=True,
                           capture_output=True)
        with open(path("alice.pub")) as pub, open(path("authorized"), "w") as authorized:
            authorized.write("# who may connect\n" + pub.read())
        # A CURVE server does not answer a plaintext readiness ping: it is up once it has
        # written its endpoint.
        self.log = open(path("server.log"), "w+")
        self.addCleanup(self.log.close)
        self.server = subprocess.Popen(
            [binary, "--bind", "tcp://127.0.0.1:*", "--endpoint-file", path("endpoint"),
             "--curve-secret-key", path("server.key"), "--curve-authorized-keys",
             path("authorized")], stderr=self.log)
        self.addCleanup(self._stop)
        deadline = time.monotonic() + 20
        while not os.path.exists(path("endpoint")) and time.monotonic() < deadline:
            time.sleep(0.05)
        with open(path("endpoint")) as f:
            self.address = f.read().strip()
        self.alice = CurveKeys.from_files(path("server.pub"), path("alice.key"))
        self.server_pub = self.alice.server_public

    def _stop(self) -> None:
        self.server.send_signal(signal.SIGTERM)
        self.server.wait(timeout=20)

    def test_an_authorized_client_works(self) -> None:
        with SvcEnv(self.address, seed=1, curve=self.alice, **SMALL) as env:
            obs, info = env.reset()
            self.assertEqual(obs.shape, (4, 11, 11))
            env.step(3)

    def test_an_unknown_key_is_refused_and_logged(self) -> None:
        stranger = CurveKeys.generate(self.server_pub)
        with self.assertRaises(SvcTimeout):
            SvcEnv(self.address, seed=1, timeout=1.5, curve=stranger, **SMALL).reset()
        deadline = time.monotonic() + 5
        while time.monotonic() < deadline:
            self.log.seek(0)
            if stranger.public in self.log.read():
                return
            time.sleep(0.05)
        self.fail("the refused key is not in the server's log")


if __name__ == "__main__":
    unittest.main()
