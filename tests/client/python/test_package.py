"""The build tree is usable as the README says: PYTHONPATH=<build>/python and nothing else."""

from __future__ import annotations

import os
import subprocess
import sys
import tempfile
import unittest

PYTHON_DIR = os.environ.get("SVC_PYTHON_DIR", "")


@unittest.skipUnless(PYTHON_DIR, "SVC_PYTHON_DIR is not set (CTest sets it to <build>/python)")
class BuildTreeTest(unittest.TestCase):
    def run_python(self, code: str) -> subprocess.CompletedProcess[str]:
        env = {"PATH": os.environ.get("PATH", "/usr/bin"), "PYTHONPATH": PYTHON_DIR,
               "PYTHONDONTWRITEBYTECODE": "1"}
        with tempfile.TemporaryDirectory() as cwd:  # nothing of the source tree around
            return subprocess.run([sys.executable, "-c", code], cwd=cwd, env=env,
                                  capture_output=True, text=True, timeout=60)

    def test_client_and_protocol_module_import_side_by_side(self) -> None:
        result = self.run_python(
            "import svc_client, svc.v1.svc_pb2 as pb\n"
            "from svc_client import SvcEnv, SvcVectorEnv\n"
            "assert svc_client.PROTOCOL_VERSION == pb.PROTOCOL_VERSION_CURRENT == 1\n"
            "print(svc_client.__file__)\n")
        self.assertEqual(result.returncode, 0, result.stderr)
        self.assertTrue(result.stdout.strip().startswith(PYTHON_DIR), result.stdout)

    def test_every_source_module_is_in_the_build_tree(self) -> None:
        source = os.path.join(os.path.dirname(__file__), "..", "..", "..", "client", "python",
                              "svc_client")
        wanted = {f for f in os.listdir(source) if f.endswith(".py")}
        built = set(os.listdir(os.path.join(PYTHON_DIR, "svc_client")))
        self.assertLessEqual(wanted, built)


if __name__ == "__main__":
    unittest.main()
