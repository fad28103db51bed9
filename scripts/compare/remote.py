"""What one comparison task does on a Dask worker: in a scratch directory of its own, it lays
out the input files it was handed (a checkpoint to resume or evaluate, a training log to go
on with), starts an svc-server of its own on the worker's loopback (unless the task names
servers to use), runs the svc-agent command with the output directory's paths moved into the
scratch directory, and hands back the files the command wrote, its output and how long it
took. Nothing is left behind: the scratch directory, the server and, should the worker die,
the agent (die_with_parent) all go with the task.

compare.cluster ships this package to the workers by value, so a worker needs svc's
programs (under the build directory it is told) and Debian's python3-distributed, not this
repository."""

import os
import shutil
import subprocess
import tempfile
import time

from .runner import Server, StageError, die_with_parent, find_program

# Stands for the worker's own server in a command's --connect: replaced, on the worker, by
# the endpoint of the svc-server the task starts there.
WORKER_SERVER = "WORKER_SVC_SERVER"


def retarget(argv, out, root):
    """The command with every path under `out` (the comparison's output directory on the
    machine that submitted it) moved to the same place under `root`."""
    prefix = out.rstrip(os.sep) + os.sep
    return [root + os.sep + a[len(prefix):] if a.startswith(prefix) else a for a in argv]


def _worker():
    try:
        from distributed import get_worker
        return get_worker()
    except (ImportError, ValueError):
        return None  # called outside a worker (a unit test): nothing to report to


def run_task(spec, inputs):
    """spec: {"key": the task's key, "stage": its name, "argv": its command as the
    submitting machine built it, "out": that machine's output directory, "build": where the
    programs are on this worker, "outputs": the files it writes, relative to out, "log": its
    log, likewise, "timeout": seconds, "topic": where to announce each attempt}; inputs:
    {path relative to out: bytes}.

    Returns {"returncode" (None if it timed out or could not start), "error": why it could
    not run, or None, "files": {relative path: bytes} of the outputs it wrote, "log": its
    output (bytes), "worker": this worker's address, "start": Unix time, "seconds"}."""
    worker = _worker()
    address = worker.address if worker else "local"
    if worker:
        # One event per attempt: a task whose worker died is run again elsewhere, and the
        # submitter counts its attempts from these.
        worker.log_event(spec["topic"], {"key": spec["key"], "worker": address})
    start = time.time()
    began = time.monotonic()
    result = {"returncode": None, "error": None, "files": {}, "log": b"", "worker": address,
              "start": start, "seconds": 0.0}
    root = tempfile.mkdtemp(prefix="svc-compare-")
    server = None
    try:
        for rel, data in inputs.items():
            path = os.path.join(root, rel)
            os.makedirs(os.path.dirname(path), exist_ok=True)
            with open(path, "wb") as f:
                f.write(data)
        for rel in list(spec["outputs"]) + [spec["log"]]:
            os.makedirs(os.path.dirname(os.path.join(root, rel)), exist_ok=True)
        argv = retarget(spec["argv"], spec["out"], root)
        argv[0] = find_program(spec["build"], os.path.basename(argv[0]), spec["stage"])
        if WORKER_SERVER in argv:
            server = Server(find_program(spec["build"], "svc-server", spec["stage"]),
                            os.path.join(root, "server.log"))
            endpoint = server.start()
            argv = [endpoint if a == WORKER_SERVER else a for a in argv]
        log = os.path.join(root, spec["log"])
        with open(log, "wb") as f:
            p = subprocess.Popen(argv, stdout=f, stderr=subprocess.STDOUT,
                                 stdin=subprocess.DEVNULL, preexec_fn=die_with_parent())
            try:
                result["returncode"] = p.wait(timeout=spec["timeout"])
            except subprocess.TimeoutExpired:
                p.kill()
                p.wait()
                result["error"] = f"no result within {spec['timeout']:.0f} s"
        with open(log, "rb") as f:
            result["log"] = f.read()
        for rel in spec["outputs"]:
            path = os.path.join(root, rel)
            if os.path.isfile(path):
                with open(path, "rb") as f:
                    result["files"][rel] = f.read()
    except StageError as e:
        result["error"] = f"{e} (on worker {address})"
    except OSError as e:
        result["error"] = f"{e} (on worker {address})"
    finally:
        if server:
            server.stop()
        shutil.rmtree(root, ignore_errors=True)
        result["seconds"] = time.monotonic() - began
    return result
