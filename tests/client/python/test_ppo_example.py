"""client_examples/python/ppo_torch.py, the PyTorch PPO example, learns (label: learning).

It is run as a user would run it, briefly (24,576 steps of 16 copies), against a real
server: it must clean clearly more of the dirt than the random walk on the same 64 held-out
maps (seeds 900000 + i, which it measures in the same run), print its progress, and save a
plot of its learning curve. Needs Debian's python3-torch and python3-matplotlib; skipped
with that message without them.

Measured once at these settings on training seeds 1, 2, 3: dirt_cleaned 0.618, 0.685,
0.701 (spread 0.08) against the random walk's 0.314: the bar is random + 0.20.
"""

from __future__ import annotations

import json
import os
import subprocess
import sys
import tempfile
import unittest

from svc_testing import ModuleServer

SERVER = ModuleServer()
tearDownModule = SERVER.stop
EXAMPLE = os.environ.get("SVC_PPO_TORCH", os.path.join(
    os.path.dirname(__file__), "..", "..", "..", "client_examples", "python", "ppo_torch.py"))


def setUpModule() -> None:
    for module in ("torch", "matplotlib"):
        try:
            __import__(module)
        except ImportError:
            raise unittest.SkipTest(f"{module} is not installed: apt-get install python3-torch "
                                    "python3-matplotlib (scripts/install-deps.sh)") from None
    SERVER.start()


class PpoExampleTest(unittest.TestCase):
    def test_learns_prints_progress_and_saves_its_curve(self) -> None:
        with tempfile.TemporaryDirectory(prefix="svc-ppo-") as tmp:
            plot = os.path.join(tmp, "curve.png")
            done = subprocess.run(
                [sys.executable, "-B", EXAMPLE, "--address", SERVER.address, "--seed", "1",
                 "--total-steps", "24576", "--plot", plot],
                capture_output=True, text=True, timeout=600, env=dict(os.environ))
            self.assertEqual(done.returncode, 0, done.stderr)
            lines = done.stdout.strip().splitlines()
            progress = [line for line in lines if line.startswith("update ")]
            self.assertEqual(len(progress), 24, "one progress line per update")
            self.assertIn("steps/s", progress[0])
            result = json.loads(lines[-1])
            print(f"\nppo_torch.py: {result['steps']} steps in {result['train_seconds']} s; "
                  f"held-out dirt_cleaned {result['ppo']['dirt_cleaned']:.3f}, random walk "
                  f"{result['random_walk']['dirt_cleaned']:.3f}", flush=True)
            self.assertEqual(result["steps"], 24576)
            self.assertGreaterEqual(result["ppo"]["dirt_cleaned"],
                                    result["random_walk"]["dirt_cleaned"] + 0.20)
            with open(plot, "rb") as f:
                self.assertEqual(f.read(8), b"\x89PNG\r\n\x1a\n", "a PNG picture")
            self.assertGreater(os.path.getsize(plot), 10_000, "a plot, not an empty image")


if __name__ == "__main__":
    unittest.main()
