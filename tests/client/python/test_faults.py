"""What a user sees when the server hangs, restarts, or the handle is someone else's."""

from __future__ import annotations

import threading
import time
import unittest

from svc_client import Connection, NotFoundError, SvcEnv, SvcError, SvcTimeout
from svc_client._proto import pb

from svc_testing import ServerProcess

MARGIN = 0.5
SMALL = dict(height=12, width=12, collision="bump")


class FaultsTest(unittest.TestCase):
    def setUp(self) -> None:
        self.server = ServerProcess().start()
        self.addCleanup(self.server.close)

    def test_hung_server_times_out_then_the_same_env_goes_on(self) -> None:
        with SvcEnv(self.server.address, seed=1, timeout=0.5, render_mode="rgb_array",
                    **SMALL) as env:
            env.reset()
            self.server.pause()
            resume = threading.Timer(1.0, self.server.resume)
            try:
                start = time.monotonic()
                with self.assertRaises(SvcTimeout):
                    env.step(2)
                self.assertLess(time.monotonic() - start, 0.5 + MARGIN)
                # Retried at once, while the server still hangs: the fresh socket (same
                # identity, so the handle is still ours) says hello and waits; the server
                # then answers the step given up on too, which must not be taken for this.
                env.connection.timeout = 10.0
                resume.start()
                frame = env.render()
            finally:
                resume.cancel()
                self.server.resume()
            self.assertEqual(frame.shape, (96, 192, 3))
            _, _, _, _, info = env.step(2)
            self.assertIn(info["steps"], (1, 2), "the step given up on may have happened")
            self.assertEqual(env.connection.reconnects, 1)

    def test_restarted_server_says_not_found_for_the_old_handle(self) -> None:
        env = SvcEnv(self.server.address, seed=1, timeout=2.0, **SMALL)
        try:
            env.reset()
            address = self.server.address
            self.server.stop()
            self.server.start(address=address)
            start = time.monotonic()
            with self.assertRaises(NotFoundError) as caught:
                env.step(2)
            self.assertLess(time.monotonic() - start, 2.0 + MARGIN)
            self.assertEqual(caught.exception.code, "NOT_FOUND")
        finally:
            env.close()
        with SvcEnv(self.server.address, seed=1, **SMALL) as fresh:
            self.assertEqual(fresh.reset()[0].shape, (4, 11, 11))

    def test_another_clients_handle_is_refused(self) -> None:
        with SvcEnv(self.server.address, seed=1, **SMALL) as env, \
                Connection(self.server.address) as other:
            env.reset()
            request = pb.Request(step=pb.StepRequest(handle=env.handle, actions=b"\x02"))
            with self.assertRaises(SvcError) as caught:
                other.call(request, "step")
            self.assertIn(caught.exception.code, ("PERMISSION_DENIED", "NOT_FOUND"))
            self.assertEqual(env.step(2)[4]["steps"], 1, "the owner's episode is untouched")


if __name__ == "__main__":
    unittest.main()
