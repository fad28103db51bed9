"""Running the comparison's programs: finding them, a server of our own on a free loopback
port, and the agents' processes with their output forwarded line by line."""

import ctypes
import os
import shlex
import signal
import socket
import subprocess
import threading
import time

_PR_SET_PDEATHSIG = 1


def die_with_parent():
    """A preexec_fn for Popen: the child gets SIGKILL when the thread that started it dies,
    so a comparison or a Dask worker killed outright leaves no svc-server or svc-agent
    behind. The C library is looked up here, in the parent, not in the child between fork
    and exec, where loading it could wait for a lock another thread held at the fork."""
    prctl = ctypes.CDLL(None, use_errno=True).prctl

    def set_death_signal():
        prctl(_PR_SET_PDEATHSIG, signal.SIGKILL, 0, 0, 0)

    return set_death_signal


class StageError(Exception):
    """A stage failed: names the stage and the command, with the end of its output."""

    def __init__(self, stage, message, command=None, tail=()):
        self.stage, self.command, self.tail = stage, command, list(tail)
        text = f"stage '{stage}' failed: {message}"
        if command:
            text += f"\n  command: {shlex.join(command)}"
        if self.tail:
            text += "\n  last output:\n" + "\n".join("    " + t for t in self.tail)
        super().__init__(text)


def say(message):
    print(f"compare_agents: {message}", flush=True)


def find_program(build_dir, name, stage):
    """The executable `name` under the build directory: the usual places first, then any."""
    for sub in ("", "bin", "server/daemon", "server", "agent/cli", "agent"):
        p = os.path.join(build_dir, sub, name)
        if os.path.isfile(p) and os.access(p, os.X_OK):
            return p
    for root, dirs, files in os.walk(build_dir):
        dirs[:] = [d for d in dirs if d != "CMakeFiles"]
        if name in files:
            p = os.path.join(root, name)
            if os.access(p, os.X_OK):
                return p
    raise StageError(stage, f"no executable {name} under {build_dir}; build it with "
                     f"`cmake --build {build_dir} --target {name}` or give --build DIR")


def program_help(program):
    """The program's --help text ('' if it has none): to use only the flags it has."""
    try:
        out = subprocess.run([program, "--help"], capture_output=True, text=True, timeout=20)
        return out.stdout + out.stderr
    except (OSError, subprocess.SubprocessError):
        return ""


def free_loopback_port():
    with socket.socket(socket.AF_INET, socket.SOCK_STREAM) as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


class Server:
    """An svc-server of our own on 127.0.0.1, stopped (SIGTERM, then SIGKILL) by stop()."""

    def __init__(self, program, log_path, threads=None):
        self.program, self.log_path, self.threads = program, log_path, threads
        self.process = None
        self.endpoint = None
        self._log = None

    def start(self, timeout=20.0):
        help_text = program_help(self.program)
        flag = next((f for f in ("--bind", "--endpoint", "--listen", "--address")
                     if f in help_text), "--bind")
        port = free_loopback_port()
        self.endpoint = f"tcp://127.0.0.1:{port}"
        command = [self.program, flag, self.endpoint]
        if "--log-level" in help_text:
            command += ["--log-level", "info"]
        if self.threads and "--threads" in help_text:
            command += ["--threads", str(self.threads)]
        self._log = open(self.log_path, "w")
        self.command = command
        self.process = subprocess.Popen(command, stdout=self._log, stderr=subprocess.STDOUT,
                                        stdin=subprocess.DEVNULL, preexec_fn=die_with_parent())
        # Ready when its port takes a TCP connection (ZeroMQ listens as soon as it binds).
        deadline = time.monotonic() + timeout
        while time.monotonic() < deadline:
            if self.process.poll() is not None:
                raise StageError("server", f"svc-server exited with status "
                                 f"{self.process.returncode} at start", command,
                                 tail(self.log_path))
            try:
                with socket.create_connection(("127.0.0.1", port), timeout=0.5):
                    return self.endpoint
            except OSError:
                time.sleep(0.1)
        self.stop()
        raise StageError("server", f"svc-server did not listen on {self.endpoint} within "
                         f"{timeout:.0f} s", command, tail(self.log_path))

    def stop(self):
        p = self.process
        if p is not None and p.poll() is None:
            p.terminate()
            try:
                p.wait(timeout=10)
            except subprocess.TimeoutExpired:
                p.kill()
                p.wait(timeout=10)
        self.process = None
        if self._log:
            self._log.close()
            self._log = None


def tail(path, lines=15):
    try:
        with open(path, errors="replace") as f:
            return [line.rstrip("\n") for line in f.readlines()[-lines:]]
    except OSError:
        return []


class Task:
    """One program run of a stage: its command, log file and the prefix of its lines; the
    files under the output directory it reads (inputs) and writes (outputs), which a task run
    elsewhere (compare.cluster) takes along and brings back. Once run: where (worker), when
    (started_at, Unix time), for how long (seconds) and in how many attempts."""

    def __init__(self, stage, command, log_path, prefix, timeout, inputs=(), outputs=()):
        self.stage, self.command, self.log_path = stage, command, log_path
        self.prefix, self.timeout = prefix, timeout
        self.inputs, self.outputs = list(inputs), list(outputs)
        self.process = None
        self.error = None
        self.seconds = None
        self.started_at = None
        self.worker = None
        self.attempts = 0


def _forward(task, quiet_after):
    """Copies the task's output to its log and, prefixed, to our stdout. Progress lines the
    agents redraw with a carriage return are shown as lines of their own."""
    last_shown = 0.0
    with open(task.log_path, "wb") as log:
        buffer = b""
        while True:
            chunk = task.process.stdout.read1(4096) if hasattr(task.process.stdout, "read1") \
                else task.process.stdout.read(4096)
            if not chunk:
                break
            log.write(chunk)
            log.flush()
            buffer += chunk
            parts = buffer.replace(b"\r", b"\n").split(b"\n")
            buffer = parts.pop()
            for part in parts:
                text = part.decode(errors="replace").rstrip()
                if not text:
                    continue
                now = time.monotonic()
                # Every line of a short run; at most one a second of a chatty one.
                if now - last_shown >= quiet_after or "error" in text.lower():
                    # svc-agent already names the agent on its progress lines.
                    shown = text if text.startswith(f"[{task.prefix}]") else \
                        f"[{task.prefix}] {text}"
                    print(f"  {shown}", flush=True)
                    last_shown = now
        if buffer.strip():
            print(f"  [{task.prefix}] {buffer.decode(errors='replace').rstrip()}", flush=True)


class LocalRunner:
    """Runs tasks on this machine, as child processes; `done(task)` is called as each one
    ends well (the record of tasks.csv)."""

    def __init__(self, done=None):
        self.done = done

    def run_tasks(self, tasks, jobs):
        run_tasks(tasks, jobs, done=self.done)

    def run_chains(self, chains, jobs):
        run_chains(chains, jobs, done=self.done)

    def close(self):
        pass


def run_tasks(tasks, jobs, quiet_after=1.0, done=None):
    """Runs the tasks, `jobs` at a time; the first failure stops the others and is raised.
    Each task's wall seconds are left in its `seconds`."""
    run_chains([[t] for t in tasks], jobs, quiet_after, done)


def run_chains(chains, jobs, quiet_after=1.0, done=None):
    """Runs chains of tasks, `jobs` chains at a time; the tasks of a chain one after the other
    (a curriculum: each stage starts from the checkpoint of the one before). The first
    failure stops everything and is raised."""
    pending = [list(c) for c in chains if c]
    running = []
    failure = None
    try:
        while (pending or running) and failure is None:
            while pending and len(running) < max(1, jobs):
                chain = pending.pop(0)
                running.append((_start(chain.pop(0), quiet_after), chain))
            time.sleep(0.05)
            for entry in list(running):
                t, rest = entry
                code = t.process.poll()
                if code is None:
                    if time.monotonic() - t.started > t.timeout:
                        t.process.kill()
                        t.process.wait()
                        t.thread.join(timeout=5)
                        failure = StageError(t.stage, f"no result within {t.timeout:.0f} s",
                                             t.command, tail(t.log_path))
                        break
                    continue
                t.thread.join(timeout=10)
                t.seconds = time.monotonic() - t.started
                running.remove(entry)
                if code != 0:
                    failure = StageError(t.stage, f"exit status {code} (log: {t.log_path})",
                                         t.command, tail(t.log_path))
                    break
                t.worker, t.attempts = "local", 1
                say(f"{t.stage}: done in {t.seconds:.1f} s")
                if done:
                    done(t)
                if rest:  # the chain's next task takes this one's place at once
                    running.append((_start(rest.pop(0), quiet_after), rest))
    finally:
        # On a failure, Ctrl-C or anything else: leave no agent running behind us.
        for t, _ in running:
            if t.process and t.process.poll() is None:
                t.process.terminate()
                try:
                    t.process.wait(timeout=10)
                except subprocess.TimeoutExpired:
                    t.process.kill()
                    t.process.wait()
    if failure:
        raise failure


def _start(t, quiet_after):
    say(f"{t.stage}: {shlex.join(t.command)}")
    try:
        t.process = subprocess.Popen(t.command, stdout=subprocess.PIPE,
                                     stderr=subprocess.STDOUT, stdin=subprocess.DEVNULL,
                                     preexec_fn=die_with_parent())
    except OSError as e:
        raise StageError(t.stage, f"cannot start: {e.strerror}", t.command)
    t.started = time.monotonic()
    t.started_at = time.time()
    t.thread = threading.Thread(target=_forward, args=(t, quiet_after), daemon=True)
    t.thread.start()
    return t
