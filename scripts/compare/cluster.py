"""The comparison's tasks on a Dask distributed cluster (`--cluster tcp://SCHEDULER:PORT`):
each training stage, evaluation and film a Dask task that runs on some worker (see
compare.remote), its files brought back into the output directory as it ends, exactly where
a local run puts them. Chains (a curriculum) stay in order: a chain's next task is submitted
when the one before it is back. Everything else is submitted at once, and the workers run as
many at a time as they have threads.

A worker that dies while it runs a task: Dask runs the task again on another, and the
attempts are counted (each attempt announces itself as an event). The cluster going away
(the scheduler lost, or no worker left for `lost_after` seconds): ClusterLost, naming what
finished (its files are in the output directory) and what did not."""

import logging
import os
import time
import uuid
import warnings

from . import remote
from .runner import StageError, say


class ClusterLost(StageError):
    """The cluster went away mid-run: what finished and what did not."""

    def __init__(self, address, why, finished, unfinished, out):
        self.finished, self.unfinished = list(finished), list(unfinished)
        super().__init__(
            "cluster", f"the cluster at {address} went away ({why}).\n"
            f"  finished ({len(self.finished)}, their files are in {out}): "
            + (", ".join(self.finished) or "nothing") + "\n"
            f"  not finished ({len(self.unfinished)}): " + (", ".join(self.unfinished) or "-"))


def connect(address, timeout=30):
    """A Dask client of the scheduler at `address`, this package shipped to the workers by
    value. StageError when Dask is not installed or the scheduler does not answer."""
    try:
        import cloudpickle
        import distributed
    except ImportError as e:
        raise StageError("cluster", f"--cluster needs Dask distributed ({e}); install Debian's "
                         "python3-distributed here and on every worker")
    import compare
    # A task carries its input files (a checkpoint is a few MiB) in itself rather than
    # scattered to one worker: if that worker died, a retry elsewhere would have lost them.
    warnings.filterwarnings("ignore", message="Large object of size", category=UserWarning)
    # This runner says what became of the cluster; Dask's client would add a traceback of
    # each attempt to reconnect to a scheduler that is gone.
    logging.getLogger("distributed.client").setLevel(logging.CRITICAL)
    # The package for what run_task calls, and its own module by name: Dask hands a function
    # to cloudpickle only when the function's module itself is registered.
    cloudpickle.register_pickle_by_value(compare)
    cloudpickle.register_pickle_by_value(remote)
    try:
        return distributed.Client(address, timeout=timeout)
    except (OSError, TimeoutError) as e:
        raise StageError("cluster", f"no Dask scheduler answers at {address} within "
                         f"{timeout} s ({e})")


class ClusterRunner:
    """Runs Tasks on the cluster a client is connected to; `done(task)` is called as each one
    ends well. worker_build: where svc-agent and svc-server are on the workers."""

    def __init__(self, client, address, worker_build, out, done=None, lost_after=120.0):
        self.client, self.address = client, address
        self.worker_build, self.out = worker_build, out
        self.done, self.lost_after = done, lost_after
        self.topic = f"svc-compare-{uuid.uuid4().hex[:12]}"
        self.finished = []  # every task that came back well, over the whole run
        self.remaining = []  # the stages not yet reached, for the message if the cluster goes
        self.gone = False

    def workers(self):
        return sorted(self.client.scheduler_info().get("workers", {}))

    def run_tasks(self, tasks, jobs=None):
        self.run_chains([[t] for t in tasks], jobs)

    def run_chains(self, chains, jobs=None):
        """Like runner.run_chains; `jobs` is the workers' business here (their threads)."""
        from concurrent.futures import CancelledError

        import distributed
        from distributed.comm.core import CommClosedError

        pending = {}  # future: (task, the rest of its chain)
        chains = [list(c) for c in chains if c]
        total, landed = sum(len(c) for c in chains), 0

        def unfinished():
            return ([t.stage for t, _ in pending.values()]
                    + [t.stage for _, rest in pending.values() for t in rest]
                    + [f"the stage {s}" for s in self.remaining])

        def lost(why):
            self.gone = True  # nothing to cancel there: asking would wait for a reconnection
            # Dask's own account of its attempts to reconnect would bury ours.
            logging.getLogger("distributed").setLevel(logging.CRITICAL)
            raise ClusterLost(self.address, why, [t.stage for t in self.finished], unfinished(),
                              self.out)

        for chain in chains:
            self._submit(chain.pop(0), chain, pending)
        no_workers_since = None
        try:
            while pending:
                try:
                    done, _ = distributed.wait(list(pending), timeout=1,
                                               return_when="FIRST_COMPLETED")
                except distributed.TimeoutError:
                    done = set()
                except CancelledError:
                    lost("its scheduler is gone")
                if self.client.status not in ("running", "connecting"):
                    lost(f"the client is {self.client.status}")
                if not done:
                    if self.client.status == "running" and not self.workers():
                        no_workers_since = no_workers_since or time.monotonic()
                        if time.monotonic() - no_workers_since > self.lost_after:
                            lost(f"no worker for {self.lost_after:.0f} s")
                    else:
                        no_workers_since = None
                    continue
                for future in done:
                    task, rest = pending.pop(future)
                    try:
                        result = future.result()
                    except (CancelledError, CommClosedError, OSError) as e:
                        pending[future] = (task, rest)
                        lost(f"{type(e).__name__} while fetching {task.stage}: {e}")
                    except distributed.KilledWorker as e:
                        raise StageError(task.stage, f"every worker that ran it died ({e})",
                                         task.command)
                    except Exception as e:  # noqa: BLE001 - whatever the task raised there
                        raise StageError(task.stage, f"it raised on its worker: {e!r}",
                                         task.command)
                    self._land(task, result, future.key)
                    landed += 1
                    say(f"{task.stage}: done on {task.worker} in {task.seconds:.1f} s"
                        + (f" (attempt {task.attempts})" if task.attempts > 1 else "")
                        + f"; {landed}/{total} of this stage's tasks")
                    if rest:
                        self._submit(rest.pop(0), rest, pending)
        finally:
            if pending and not self.gone:
                try:
                    self.client.cancel(list(pending))
                except Exception:  # noqa: BLE001 - the scheduler may be gone already
                    pass

    def _submit(self, task, rest, pending):
        key = f"{task.stage.replace(' ', '-').replace('/', 'of')}-{uuid.uuid4().hex[:8]}"
        inputs = {}
        for path in task.inputs:
            with open(path, "rb") as f:
                inputs[os.path.relpath(path, self.out)] = f.read()
        spec = {"key": key, "stage": task.stage, "argv": list(task.command), "out": self.out,
                "build": self.worker_build, "timeout": task.timeout, "topic": self.topic,
                "outputs": [os.path.relpath(p, self.out) for p in task.outputs],
                "log": os.path.relpath(task.log_path, self.out)}
        say(f"{task.stage}: submitted to the cluster as {key}")
        future = self.client.submit(remote.run_task, spec, inputs, key=key, pure=False)
        pending[future] = (task, rest)

    def _attempts(self, key):
        try:
            events = self.client.get_events(self.topic)
        except Exception:  # noqa: BLE001 - counting is a record, not a reason to fail
            return 1
        return max(1, sum(1 for _, msg in events if msg.get("key") == key))

    def _land(self, task, result, key):
        """The task's files into the output directory, its record, or its failure."""
        with open(task.log_path, "wb") as f:
            f.write(result["log"])
        task.worker, task.started_at = result["worker"], result["start"]
        task.seconds, task.attempts = result["seconds"], self._attempts(key)
        last = [line for line in result["log"].decode(errors="replace").replace(
            "\r", "\n").splitlines() if line.strip()][-15:]
        if result["error"]:
            raise StageError(task.stage, result["error"], task.command, last)
        if result["returncode"] != 0:
            raise StageError(task.stage, f"exit status {result['returncode']} on worker "
                             f"{task.worker} (log: {task.log_path})", task.command, last)
        for rel, data in result["files"].items():
            path = os.path.join(self.out, rel)
            os.makedirs(os.path.dirname(path), exist_ok=True)
            with open(path + ".part", "wb") as f:
                f.write(data)
            os.replace(path + ".part", path)  # whole or not at all, should we be stopped
        self.finished.append(task)
        if self.done:
            self.done(task)

    def close(self):
        try:
            self.client.close(timeout=1 if self.gone else 10)
        except Exception:  # noqa: BLE001 - closing a client of a scheduler that is gone
            pass
