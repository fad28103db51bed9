"""``pip install ./client/python`` in a fresh venv: the package builds its own protocol module.

The venv is made as the README says (``python3 -m venv --system-site-packages``, so it sees
Debian's python3-zmq, -protobuf and -numpy) and pip builds the wheel with Debian's setuptools
and protoc, offline (``--no-index``: this test never reaches a package index). Only
``client/python`` and ``proto/`` are copied for the build, so the package needs nothing else
of the repository, and the installed client then plays against a real svc-server from a
folder with no source tree around.
"""

from __future__ import annotations

import os
import shutil
import subprocess
import sys
import tempfile
import unittest
from svc_testing import ModuleServer

REPO = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", "..", ".."))
SERVER = ModuleServer()
setUpModule, tearDownModule = SERVER.start, SERVER.stop


def _has_venv_and_pip() -> bool:
    probe = subprocess.run([sys.executable, "-c", "import ensurepip, venv"], capture_output=True)
    return probe.returncode == 0 and shutil.which("protoc") is not None


@unittest.skipUnless(_has_venv_and_pip(), "needs Debian's python3-venv, python3-pip and "
                     "protobuf-compiler (scripts/install-deps.sh installs them)")
class PipInstallTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls) -> None:
        cls.tmp = tempfile.TemporaryDirectory(prefix="svc-pip-")
        root = cls.tmp.name
        src = os.path.join(root, "src")
        shutil.copytree(os.path.join(REPO, "client", "python"),
                        os.path.join(src, "client", "python"),
                        ignore=shutil.ignore_patterns("build", "*.egg-info", "__pycache__"))
        shutil.copytree(os.path.join(REPO, "proto"), os.path.join(src, "proto"))
        cls.venv = os.path.join(root, "venv")
        env = {"PATH": os.environ.get("PATH", "/usr/bin"), "HOME": root,
               "PIP_DISABLE_PIP_VERSION_CHECK": "1"}
        subprocess.run([sys.executable, "-m", "venv", "--system-site-packages", cls.venv],
                       check=True, capture_output=True, env=env, timeout=120)
        cls.install = subprocess.run(
            [os.path.join(cls.venv, "bin", "pip"), "install", "--no-build-isolation",
             "--no-index", os.path.join(src, "client", "python")],
            capture_output=True, text=True, env=env, timeout=300)
        cls.env = env

    @classmethod
    def tearDownClass(cls) -> None:
        cls.tmp.cleanup()

    def venv_python(self, code: str) -> subprocess.CompletedProcess[str]:
        with tempfile.TemporaryDirectory() as cwd:  # no source tree, no PYTHONPATH
            return subprocess.run([os.path.join(self.venv, "bin", "python"), "-c", code],
                                  cwd=cwd, env=self.env, capture_output=True, text=True,
                                  timeout=120)

    def test_pip_install_succeeds(self) -> None:
        self.assertEqual(self.install.returncode, 0, self.install.stdout + self.install.stderr)

    def test_installed_package_holds_the_generated_protocol_module(self) -> None:
        self.assertEqual(self.install.returncode, 0, self.install.stderr)
        result = self.venv_python(
            "import svc_client, svc.v1.svc_pb2 as pb, sys\n"
            "assert svc_client.PROTOCOL_VERSION == pb.PROTOCOL_VERSION_CURRENT\n"
            "print(svc_client.__file__); print(pb.__file__); print(svc_client.__version__)\n")
        self.assertEqual(result.returncode, 0, result.stderr)
        client_file, pb_file, version = result.stdout.split()
        self.assertTrue(client_file.startswith(self.venv), client_file)
        self.assertTrue(pb_file.startswith(self.venv), pb_file)
        self.assertRegex(version, r"^\d+\.\d+\.\d+$")

    def test_installed_client_plays_against_a_real_server(self) -> None:
        self.assertEqual(self.install.returncode, 0, self.install.stderr)
        result = self.venv_python(
            "from svc_client import SvcEnv\n"
            f"with SvcEnv({SERVER.address!r}, seed=5, render_mode='rgb_array', height=12, "
            "width=12, max_steps=30, collision='bump') as env:\n"
            "    obs, info = env.reset()\n"
            "    steps = 0\n"
            "    while True:\n"
            "        obs, r, term, trunc, info = env.step(steps % 4)\n"
            "        steps += 1\n"
            "        if term or trunc: break\n"
            "    frame = env.render()\n"
            "print(obs.shape, steps, info['steps'], frame.shape[2])\n")
        self.assertEqual(result.returncode, 0, result.stderr)
        self.assertEqual(result.stdout.split(), ["(4,", "11,", "11)", "30", "30", "3"])


if __name__ == "__main__":
    unittest.main()
