"""client_examples/python/random_agent.py runs against a real server and reports metrics."""

from __future__ import annotations

import os
import re
import subprocess
import sys
import unittest
from typing import List, Optional

from svc_testing import ServerProcess, dead_address

SERVER: Optional[ServerProcess] = None
AGENT = os.environ.get("SVC_RANDOM_AGENT", os.path.join(
    os.path.dirname(__file__), "..", "..", "..", "client_examples", "python", "random_agent.py"))


def setUpModule() -> None:
    global SERVER
    SERVER = ServerProcess().start()


def tearDownModule() -> None:
    if SERVER is not None:
        SERVER.close()


def run_agent(args: List[str]) -> subprocess.CompletedProcess[str]:
    return subprocess.run([sys.executable, "-B", AGENT, *args], capture_output=True, text=True,
                          timeout=60, env=dict(os.environ))


class RandomAgentTest(unittest.TestCase):
    def test_runs_episodes_and_prints_their_metrics(self) -> None:
        assert SERVER is not None
        result = run_agent(["--address", SERVER.address, "--episodes", "3", "--seed", "3",
                            "--height", "12", "--width", "12", "--max-steps", "40",
                            "--collision", "bump", "--no-stop"])
        self.assertEqual(result.returncode, 0, result.stderr)
        lines = result.stdout.strip().splitlines()
        self.assertEqual(len(lines), 3, result.stdout)
        for i, line in enumerate(lines):
            self.assertTrue(line.startswith(f"episode {i}: truncated steps=40 "), line)
            for metric in ("return", "cleaned", "dirt_cleaned", "efficiency", "wasted_moves",
                           "heavy_entries", "collisions", "coverage"):
                self.assertRegex(line, rf"\b{metric}=")
        again = run_agent(["--address", SERVER.address, "--episodes", "3", "--seed", "3",
                           "--height", "12", "--width", "12", "--max-steps", "40",
                           "--collision", "bump", "--no-stop"])
        self.assertEqual(again.stdout, result.stdout, "a seeded run is reproducible")

    def test_server_error_is_one_line_and_exit_1(self) -> None:
        assert SERVER is not None
        result = run_agent(["--address", SERVER.address, "--episodes", "1", "--height", "3"])
        self.assertEqual(result.returncode, 1)
        self.assertRegex(result.stderr, re.compile(r"INVALID_ARGUMENT.*config\.height"))
        self.assertNotIn("Traceback", result.stderr)

    def test_dead_server_is_a_timeout_not_a_hang(self) -> None:
        result = run_agent(["--address", dead_address(), "--timeout", "0.3"])
        self.assertEqual(result.returncode, 1)
        self.assertIn("DEADLINE_EXCEEDED", result.stderr)


if __name__ == "__main__":
    unittest.main()
