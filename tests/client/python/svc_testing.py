"""Test support: a real svc-server on a free loopback port, and a scriptable fake peer.

CTest passes the server binary in ``SVC_SERVER`` (``$<TARGET_FILE:svc-server>``). Each
test module starts one server in ``setUpModule`` and stops it in ``tearDownModule``, so a
module is self-contained and leaves no process behind.
"""

from __future__ import annotations

import ctypes
import os
import signal
import socket
import subprocess
import sys
import tempfile
import threading
import time
import unittest
from typing import Any, Callable, List, Optional

import zmq

from svc_client import Connection, SvcTimeout
from svc_client._proto import pb

#: The world's metric names (docs/world.md, Infos and metrics), written out here (not imported) so a rename is caught.
SPEC_INFO_KEYS = frozenset({
    "cleaned", "dirt_left", "initial_dirt", "steps", "dirt_cleaned", "efficiency",
    "wasted_moves", "heavy_entries", "collisions", "coverage", "return",
})


def _die_with_parent() -> None:
    """In the child: SIGKILL when the test process dies, so no server outlives its test."""
    libc = ctypes.CDLL(None, use_errno=True)
    libc.prctl(1, signal.SIGKILL)  # PR_SET_PDEATHSIG


def free_port() -> int:
    """A loopback TCP port nobody listens on right now."""
    with socket.socket(socket.AF_INET, socket.SOCK_STREAM) as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def dead_address() -> str:
    """An endpoint where nothing listens (nothing is started on it)."""
    return f"tcp://127.0.0.1:{free_port()}"


class ServerProcess:
    """One svc-server child process bound to a free loopback port."""

    def __init__(self, extra_args: Optional[List[str]] = None) -> None:
        binary = os.environ.get("SVC_SERVER")
        if not binary:
            raise unittest.SkipTest("SVC_SERVER is not set (CTest sets it to svc-server)")
        self.binary = binary
        self.extra_args = list(extra_args or [])
        self.process: Optional[subprocess.Popen[bytes]] = None
        self._dir = tempfile.TemporaryDirectory(prefix="svc-python-test-")
        self.log = open(os.path.join(self._dir.name, "server.log"), "w+b")
        self.address = ""

    def start(self, address: Optional[str] = None, ready_timeout: float = 10.0) -> "ServerProcess":
        """Starts the server and waits until it answers a ping.

        Without ``address`` the server picks a free loopback port itself (``--bind
        tcp://127.0.0.1:*``) and writes it to ``--endpoint-file``: no port race.
        """
        endpoint_file = os.path.join(self._dir.name, "endpoint")
        if os.path.exists(endpoint_file):
            os.remove(endpoint_file)
        self.process = subprocess.Popen(
            [self.binary, "--bind", address or "tcp://127.0.0.1:*", "--endpoint-file",
             endpoint_file, "--log-level", "info", *self.extra_args],
            stdin=subprocess.DEVNULL, stdout=self.log, stderr=subprocess.STDOUT,
            preexec_fn=_die_with_parent)
        deadline = time.monotonic() + ready_timeout
        while time.monotonic() < deadline and self.process.poll() is None:
            if os.path.exists(endpoint_file):
                with open(endpoint_file, encoding="utf-8") as f:
                    self.address = f.read().strip()
                if self.address and self._answers(deadline):
                    return self
            time.sleep(0.02)
        self.stop()
        raise RuntimeError(f"svc-server did not start:\n{self.output()}")

    def _answers(self, deadline: float) -> bool:
        with Connection(self.address, timeout=0.5, connect=False) as probe:
            while time.monotonic() < deadline:
                try:
                    probe.ping()
                    return True
                except SvcTimeout:
                    continue
        return False

    def output(self) -> str:
        """Everything the server logged so far (for failure messages)."""
        self.log.seek(0)
        return self.log.read().decode("utf-8", "replace")

    def stop(self) -> Optional[int]:
        """SIGTERM, then SIGKILL after 5 s; returns the exit status."""
        if self.process is None:
            return None
        process, self.process = self.process, None
        if process.poll() is None:
            process.send_signal(signal.SIGTERM)
            try:
                process.wait(timeout=5)
            except subprocess.TimeoutExpired:
                process.kill()
                process.wait(timeout=5)
        if process.returncode != 0:
            sys.stderr.write(f"svc-server exited with {process.returncode}:\n{self.output()}\n")
        return process.returncode

    def close(self) -> None:
        """stop() and remove the log and its directory; the object is done."""
        self.stop()
        self.log.close()
        self._dir.cleanup()

    def pause(self) -> None:
        """SIGSTOP: the server is alive but answers nothing (a hung server)."""
        assert self.process is not None
        self.process.send_signal(signal.SIGSTOP)

    def resume(self) -> None:
        """SIGCONT after pause()."""
        assert self.process is not None
        self.process.send_signal(signal.SIGCONT)


class ModuleServer:
    """One svc-server for a whole test module:

        SERVER = ModuleServer()
        setUpModule, tearDownModule = SERVER.start, SERVER.stop
    """

    def __init__(self) -> None:
        self.process: Optional[ServerProcess] = None

    def start(self) -> None:
        self.process = ServerProcess().start()

    def stop(self) -> None:
        if self.process is not None:
            self.process.close()
            self.process = None

    @property
    def address(self) -> str:
        assert self.process is not None, "the module's server is not started"
        return self.process.address


class FakePeer:
    """A ROUTER on a free port answering each request with ``handler(request)``.

    With ``curve_secret`` (Z85) it is a CurveZMQ server with that secret key.

    ``handler`` returns a list of replies to send, each a pb.Response or raw bytes (an
    empty list: no answer). Every (routing id, request) received is kept in ``received``.
    """

    def __init__(self, handler: Callable[[Any], List[Any]],
                 curve_secret: Optional[bytes] = None) -> None:
        self.handler = handler
        self.received: List[tuple[bytes, Any]] = []
        self._context = zmq.Context.instance()
        self._socket = self._context.socket(zmq.ROUTER)
        self._socket.setsockopt(zmq.LINGER, 0)
        self._socket.setsockopt(zmq.ROUTER_HANDOVER, 1)
        if curve_secret is not None:  # a CurveZMQ server (no ZAP handler: any client key)
            self._socket.setsockopt(zmq.CURVE_SERVER, 1)
            self._socket.setsockopt(zmq.CURVE_SECRETKEY, curve_secret)
        port = self._socket.bind_to_random_port("tcp://127.0.0.1")
        self.address = f"tcp://127.0.0.1:{port}"
        self._stop = threading.Event()
        self._thread = threading.Thread(target=self._run, daemon=True)
        self._thread.start()

    def _run(self) -> None:
        while not self._stop.is_set():
            if not self._socket.poll(50):
                continue
            frames = self._socket.recv_multipart()
            request = pb.Request()
            request.ParseFromString(frames[-1])
            self.received.append((frames[0], request))
            for reply in self.handler(request):
                data = reply if isinstance(reply, bytes) else reply.SerializeToString()
                self._socket.send_multipart([frames[0], data])

    def close(self) -> None:
        """Stops the thread and closes the socket."""
        self._stop.set()
        self._thread.join(timeout=5)
        self._socket.close(linger=0)

    def __enter__(self) -> "FakePeer":
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()


def hello_reply(request: Any, version: int = 1) -> Any:
    """A HelloResponse for ``request`` as a v1 server would send it."""
    return pb.Response(request_id=request.request_id,
                       hello=pb.HelloResponse(protocol_version=version, server_version="fake"))
