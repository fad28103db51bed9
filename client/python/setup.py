"""The package build generates the protocol module; everything else is in pyproject.toml.

``svc/v1/svc_pb2.py`` is protoc's output for proto/svc/v1/svc.proto, the single source of
the wire protocol, and is never committed: build_py runs protoc into the build folder so
the wheel holds ``svc_client`` and ``svc.v1.svc_pb2`` side by side, as the CMake build tree
does. ``SVC_PROTO_DIR`` names the folder holding ``svc/v1/svc.proto`` when the package is
built away from the repository; ``PROTOC`` names the compiler.
"""

import os
import shutil
import subprocess
from pathlib import Path

from setuptools import setup
from setuptools.command.build_py import build_py

HERE = Path(__file__).resolve().parent
PROTO = Path("svc") / "v1" / "svc.proto"


def proto_dir() -> Path:
    root = Path(os.environ.get("SVC_PROTO_DIR", HERE.parent.parent / "proto"))
    if not (root / PROTO).is_file():
        raise SystemExit(f"svc-client: {root / PROTO} not found; build from the svc repository "
                         "(client/python) or set SVC_PROTO_DIR to the folder holding svc/v1/svc.proto")
    return root


def protoc() -> str:
    compiler = os.environ.get("PROTOC") or shutil.which("protoc")
    if not compiler:
        raise SystemExit("svc-client: protoc not found; on Debian: apt-get install protobuf-compiler")
    return compiler


class BuildPyWithProtocol(build_py):
    """build_py, then protoc's Python output into the same build folder."""

    def run(self) -> None:
        super().run()
        root = proto_dir()
        out = Path(self.build_lib)
        out.mkdir(parents=True, exist_ok=True)
        subprocess.run([protoc(), f"--proto_path={root}", f"--python_out={out}", str(root / PROTO)],
                       check=True)


setup(cmdclass={"build_py": BuildPyWithProtocol})
