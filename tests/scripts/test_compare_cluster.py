"""compare_agents --cluster on a real Dask cluster: a dask scheduler and two dask workers on
loopback, the real svc-server and svc-agent, tiny budgets, two training seeds and a
two-stage curriculum. The cluster's compare.csv equals a local run's, tasks ran on both
workers, a curriculum's stages ran in order and independent trainings side by side; a
worker SIGKILLed while it runs a task: the run completes, identical, the task's second
attempt recorded; the scheduler SIGKILLed mid-run: a clear error naming what finished and
what did not, the finished parts kept.

Usage: test_compare_cluster.py BUILD_DIR OUT_DIR   (Debian's /usr/bin/python3 with
python3-distributed and python3-psutil, which scripts/install-deps.sh installs)"""

import csv
import datetime
import json
import logging
import os
import shutil
import signal
import subprocess
import sys
import time
import unittest

HERE = os.path.dirname(os.path.abspath(__file__))
SCRIPT = os.path.join(os.path.dirname(os.path.dirname(HERE)), "scripts", "compare_agents")
sys.path.insert(0, HERE)

from check_outputs import check_outputs  # noqa: E402

BUILD, OUT = sys.argv[1], sys.argv[2]
PYTHON = "/usr/bin/python3"
AGENTS = ["greedy", "a2c"]
EPISODES = 4
# Tiny, but a task lasts long enough (a second or more) to be caught running and killed.
TINY = ["--build", BUILD, "--agents", ",".join(AGENTS), "--seeds", "2",
        "--curriculum", "8x8:3000,12x12:3000", "--envs", "4", "--episodes", str(EPISODES),
        "--height", "12", "--width", "12", "--max-steps", "60", "--film-size", "8",
        "--film-steps", "10", "--reference", os.path.join(OUT, "no-reference")]

try:
    import distributed
    import psutil
except ImportError as e:
    sys.exit(f"test_compare_cluster: {e}: install python3-distributed and python3-psutil "
             "(bash scripts/install-deps.sh)")


def read_tasks(out):
    with open(os.path.join(out, "tasks.csv"), newline="") as f:
        return list(csv.DictReader(f))


def read_bytes(path):
    with open(path, "rb") as f:
        return f.read()


def compare_agents(out, *extra):
    return [PYTHON, SCRIPT, *TINY, "--out", out, *extra]


class Cluster:
    """A dask scheduler and named workers (one thread each, no nanny: SIGKILL takes the
    worker itself) on 127.0.0.1, every listening socket on loopback, files in `root`."""

    def __init__(self, root, names):
        self.root = root
        os.makedirs(root, exist_ok=True)
        self.file = os.path.join(root, "scheduler.json")
        self.processes = {}
        self._start("scheduler", ["distributed.cli.dask_scheduler", "--host", "127.0.0.1",
                                  "--port", "0", "--dashboard-address", "127.0.0.1:0",
                                  "--scheduler-file", self.file])
        deadline = time.monotonic() + 60
        while not os.path.isfile(self.file):
            if time.monotonic() > deadline or self.processes["scheduler"].poll() is not None:
                raise RuntimeError("the dask scheduler did not start: "
                                   + open(os.path.join(root, "scheduler.log")).read()[-2000:])
            time.sleep(0.2)
        with open(self.file) as f:
            self.address = json.load(f)["address"]
        for name in names:
            self.add_worker(name)
        self.client = distributed.Client(self.address, timeout=60)
        self.client.wait_for_workers(len(names), timeout=120)

    def add_worker(self, name):
        """Starts a worker; it joins the cluster a few seconds later."""
        self._start(name, ["distributed.cli.dask_worker", self.address, "--host", "127.0.0.1",
                           "--dashboard-address", "127.0.0.1:0", "--nthreads", "1",
                           "--no-nanny", "--name", name, "--local-directory",
                           os.path.join(self.root, name)])

    def _start(self, name, module_args):
        log = open(os.path.join(self.root, f"{name}.log"), "w")
        env = dict(os.environ, TMPDIR=self.root)  # the tasks' scratch directories
        self.processes[name] = subprocess.Popen([PYTHON, "-m", *module_args], stdout=log,
                                                stderr=subprocess.STDOUT, env=env,
                                                start_new_session=True)

    def workers(self):
        """{name: address} of the workers the scheduler knows."""
        return {w["name"]: a for a, w in self.client.scheduler_info()["workers"].items()}

    def kill(self, name):
        if name == "scheduler":  # our client would only wait to reconnect
            logging.getLogger("distributed").setLevel(logging.CRITICAL)
            self.client.close(timeout=5)
        self.processes[name].send_signal(signal.SIGKILL)
        self.processes[name].wait(timeout=30)

    def stop(self):
        try:
            if self.client.status == "running":
                self.client.close(timeout=10)
        except Exception:  # noqa: BLE001 - the scheduler may have been killed by the test
            pass
        for p in self.processes.values():
            if p.poll() is None:
                os.killpg(p.pid, signal.SIGTERM)
        for p in self.processes.values():
            try:
                # A worker whose scheduler is gone may wait for it rather than stop.
                p.wait(timeout=5)
            except subprocess.TimeoutExpired:
                os.killpg(p.pid, signal.SIGKILL)
                p.wait(timeout=20)


def running_training(worker_pid):
    """The command of an svc-agent train the worker runs now, or None."""
    try:
        children = psutil.Process(worker_pid).children()
    except psutil.NoSuchProcess:
        return None
    for child in children:
        try:
            argv = child.cmdline()
        except psutil.Error:
            continue
        if any(a.endswith("svc-agent") for a in argv[:2]) and "train" in argv:
            return argv
    return None


class CompareOnACluster(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        shutil.rmtree(OUT, ignore_errors=True)
        os.makedirs(OUT)
        started = time.monotonic()
        r = subprocess.run(compare_agents(os.path.join(OUT, "local")), capture_output=True,
                           text=True, timeout=600)
        if r.returncode != 0:
            raise AssertionError("the local run failed:\n" + r.stdout[-3000:] + r.stderr[-3000:])
        cls.local_csv = read_bytes(os.path.join(OUT, "local", "compare.csv"))
        print(f"local run: {time.monotonic() - started:.1f} s", file=sys.stderr)
        started = time.monotonic()
        cls.cluster = Cluster(os.path.join(OUT, "cluster"), ["worker-a", "worker-b"])
        print(f"cluster started in {time.monotonic() - started:.1f} s", file=sys.stderr)

    @classmethod
    def tearDownClass(cls):
        started = time.monotonic()
        cls.cluster.stop()
        print(f"cluster stopped in {time.monotonic() - started:.1f} s", file=sys.stderr)

    def setUp(self):
        self.started = time.monotonic()

    def tearDown(self):
        print(f"{self.id().split('.')[-1]}: {time.monotonic() - self.started:.1f} s",
              file=sys.stderr)

    def test_1_the_cluster_writes_what_a_local_run_writes(self):
        out = os.path.join(OUT, "on_cluster")
        r = subprocess.run(compare_agents(out, "--cluster", self.cluster.address),
                           capture_output=True, text=True, timeout=600)
        self.assertEqual(r.returncode, 0, r.stdout[-4000:] + r.stderr[-4000:])
        self.assertEqual(read_bytes(os.path.join(out, "compare.csv")), self.local_csv)
        check_outputs(self, out, AGENTS, EPISODES, films=AGENTS, seeds=2)
        # Every file a local run writes, where it writes it.
        local = os.path.join(OUT, "local")
        for sub in ("models", "eval"):
            self.assertEqual(sorted(os.listdir(os.path.join(out, sub))),
                             sorted(os.listdir(os.path.join(local, sub))))
        for name in ("train_a2c.seed1.csv", "train_a2c.seed10001.csv", "episode_a2c.gif",
                     "logs/train_a2c_seed_10001_stage_2of2.log"):
            self.assertTrue(os.path.isfile(os.path.join(out, name)), name)
        tasks = read_tasks(out)
        workers = self.cluster.workers()
        self.assertEqual({t["worker"] for t in tasks}, set(workers.values()),
                         "tasks ran on both workers")
        self.assertEqual({t["attempts"] for t in tasks}, {"1"})
        self.assertEqual(sorted(t["task"] for t in tasks), sorted(
            t["task"] for t in read_tasks(local)))
        when = {t["task"]: (datetime.datetime.fromisoformat(t["start"]).timestamp(),
                            float(t["seconds"])) for t in tasks}
        for seed in (1, 10001):
            first, second = (when[f"train a2c seed {seed} stage {k}/2"] for k in (1, 2))
            self.assertGreaterEqual(second[0], first[0] + first[1] - 0.01,
                                    "a curriculum's second stage starts after its first")
        # The two training runs are independent: their first stages ran side by side.
        a, b = when["train a2c seed 1 stage 1/2"], when["train a2c seed 10001 stage 1/2"]
        self.assertLess(max(a[0], b[0]), min(a[0] + a[1], b[0] + b[1]))

    def test_2_a_worker_killed_mid_task(self):
        out = os.path.join(OUT, "worker_killed")
        run = subprocess.Popen(compare_agents(out, "--cluster", self.cluster.address),
                               stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
        victim, argv = None, None
        deadline = time.monotonic() + 300
        while victim is None and run.poll() is None and time.monotonic() < deadline:
            for name in ("worker-a", "worker-b"):
                argv = running_training(self.cluster.processes[name].pid)
                if argv:
                    victim = name
                    break
            time.sleep(0.02)
        self.assertIsNotNone(victim, "a worker was caught running a training")
        address = self.cluster.workers()[victim]
        self.cluster.kill(victim)
        # A machine that joins mid-run takes its share (and keeps the test short).
        self.cluster.add_worker("worker-c")
        output, _ = run.communicate(timeout=600)
        self.assertEqual(run.returncode, 0, output[-4000:])
        self.assertEqual(read_bytes(os.path.join(out, "compare.csv")), self.local_csv)
        check_outputs(self, out, AGENTS, EPISODES, films=AGENTS, seeds=2)
        # The task it held: named by the checkpoint it was writing.
        save = argv[argv.index("--save") + 1]
        stem = os.path.basename(save)  # a2c.seed<S>.stage1.ckpt or a2c.seed<S>.ckpt
        seed = stem.split(".seed")[1].split(".")[0]
        task = f"train a2c seed {seed} stage " + ("1/2" if ".stage1." in stem else "2/2")
        rows = [t for t in read_tasks(out) if t["task"] == task]
        self.assertEqual(len(rows), 1, "recorded once, not duplicated")
        self.assertEqual(rows[0]["attempts"], "2", f"{task}: its retry is recorded")
        self.assertNotEqual(rows[0]["worker"], address)
        self.assertEqual(sorted(t["task"] for t in read_tasks(out)), sorted(
            t["task"] for t in read_tasks(os.path.join(OUT, "local"))))

    def test_3_the_cluster_going_away(self):
        out = os.path.join(OUT, "scheduler_killed")
        run = subprocess.Popen(compare_agents(out, "--cluster", self.cluster.address),
                               stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
        deadline = time.monotonic() + 300
        while run.poll() is None and time.monotonic() < deadline:
            if os.path.isfile(os.path.join(out, "tasks.csv")) and read_tasks(out):
                break
            time.sleep(0.05)
        self.cluster.kill("scheduler")
        stdout, stderr = run.communicate(timeout=300)
        self.assertEqual(run.returncode, 1, stdout[-3000:] + stderr[-3000:])
        self.assertIn(f"the cluster at {self.cluster.address} went away", stderr)
        finished = [t["task"] for t in read_tasks(out)]
        self.assertTrue(finished)
        line = next(x for x in stderr.splitlines() if x.strip().startswith("finished ("))
        for task in finished:
            self.assertIn(task, line)
        self.assertRegex(stderr, r"not finished \(\d+\): .*eval")
        # What finished is kept: a finished training's checkpoint and log are in --out.
        for task in finished:
            if task.startswith("train a2c seed 1 stage 1/2"):
                self.assertTrue(os.path.isfile(os.path.join(out, "models",
                                                             "a2c.seed1.stage1.ckpt")))


if __name__ == "__main__":
    unittest.main(argv=sys.argv[:1])
