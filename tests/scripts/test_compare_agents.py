"""compare_agents without a build: its statistics, tables and figure on synthetic episodes,
and the whole script on stand-in programs (tests/scripts/fake_build), including a stage that
fails and arguments that are wrong. Run with Debian's /usr/bin/python3."""

import csv
import os
import re
import socket
import subprocess
import sys
import tempfile
import unittest

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(os.path.dirname(HERE))
SCRIPT = os.path.join(ROOT, "scripts", "compare_agents")
FAKE_BUILD = os.path.join(HERE, "fake_build")
sys.path.insert(0, os.path.join(ROOT, "scripts"))
sys.path.insert(0, HERE)

from check_outputs import check_outputs  # noqa: E402
from compare import plots, report, stats  # noqa: E402

AGENTS = ["random", "greedy", "reinforce", "svc-a2c", "a2c"]
# The metrics of the synthetic episodes, as svc-agent eval --csv writes them.
METRICS = ["cleaned", "dirt_left", "initial_dirt", "steps", "dirt_cleaned", "efficiency",
           "wasted_moves", "heavy_entries", "collisions", "coverage", "return"]


def write_eval_csv(path, agent, n, seed0=100, columns=None):
    columns = columns or ["agent", "seed"] + METRICS
    with open(path, "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(columns)
        for e in range(n):
            initial, cleaned, steps = 50, 10 + e, 40 + 2 * e
            values = {"agent": agent, "seed": seed0 + e, "cleaned": cleaned,
                      "dirt_left": initial - cleaned, "initial_dirt": initial, "steps": steps,
                      "dirt_cleaned": cleaned / initial, "efficiency": cleaned / steps,
                      "wasted_moves": steps - cleaned, "heavy_entries": e % 2,
                      "collisions": 1, "coverage": 0.3, "return": cleaned - 0.2 * steps}
            w.writerow([values[c] for c in columns])


class Statistics(unittest.TestCase):
    def test_t_critical_matches_tables(self):
        self.assertAlmostEqual(stats.t_critical_95(1), 12.706, places=3)
        self.assertAlmostEqual(stats.t_critical_95(30), 2.042, places=3)
        self.assertAlmostEqual(stats.t_critical_95(40), 2.021, places=3)
        self.assertAlmostEqual(stats.t_critical_95(99), 1.984, places=3)
        self.assertAlmostEqual(stats.t_critical_95(10**6), 1.960, places=3)

    def test_mean_and_interval(self):
        mean, half, n = stats.mean_ci95([1, 2, 3, 4])
        self.assertEqual((mean, n), (2.5, 4))
        self.assertAlmostEqual(half, 3.182 * (1.6666667 / 4) ** 0.5, places=3)
        mean, half, n = stats.mean_ci95([7])
        self.assertEqual((mean, n), (7, 1))
        self.assertNotEqual(half, half)  # nan: one episode has no interval
        self.assertEqual(stats.mean_ci95([])[2], 0)


class Tables(unittest.TestCase):
    def setUp(self):
        self.dir = tempfile.TemporaryDirectory()
        self.addCleanup(self.dir.cleanup)

    def path(self, name):
        return os.path.join(self.dir.name, name)

    def test_csv_md_and_png_from_synthetic_episodes(self):
        rows = []
        for a in AGENTS:
            write_eval_csv(self.path(f"{a}.csv"), a, 6)
            rows += report.read_eval_csv(self.path(f"{a}.csv"), a)
        report.write_compare_csv(rows, self.path("compare.csv"))
        summary = report.summarize(rows, AGENTS)
        self.assertAlmostEqual(summary["greedy"]["dirt_cleaned"][0], 12.5 / 50)
        report.write_markdown(summary, self.path("compare.md"), {"maps": "synthetic"},
                              ["a note"])
        log = self.path("train.csv")
        with open(log, "w") as f:
            f.write("steps,mean_return,dirt_cleaned\n0,-5,0.1\n100,-3,0.2\n200,nan,0.3\n")
        logs = {"a2c": report.read_training_log(log), "reinforce": None}
        self.assertEqual(logs["a2c"][0], [0.0, 100.0, 200.0])
        plots.plot_figure7(summary, logs, self.path("compare.png"), title="synthetic")
        check_outputs(self, self.dir.name, AGENTS, 6)

    def test_a_bad_eval_csv_is_a_clear_error(self):
        write_eval_csv(self.path("short.csv"), "a2c", 3, columns=["agent", "seed", "steps"])
        with self.assertRaisesRegex(report.ReportError, "no column return"):
            report.read_eval_csv(self.path("short.csv"), "a2c")
        with open(self.path("text.csv"), "w") as f:
            f.write(",".join(METRICS) + "\n" + ",".join(["x"] * 11) + "\n")
        with self.assertRaisesRegex(report.ReportError, "row 1: cleaned is 'x'"):
            report.read_eval_csv(self.path("text.csv"), "a2c")
        with self.assertRaisesRegex(report.ReportError, "cannot read"):
            report.read_eval_csv(self.path("absent.csv"), "a2c")

    def test_training_logs_without_usable_columns_are_skipped(self):
        with open(self.path("odd.csv"), "w") as f:
            f.write("when,what\n1,2\n")
        self.assertIsNone(report.read_training_log(self.path("odd.csv")))
        self.assertIsNone(report.read_training_log(self.path("absent.csv")))


def run_script(args, env=None, timeout=120):
    return subprocess.run(["/usr/bin/python3", SCRIPT, *args], capture_output=True, text=True,
                          timeout=timeout, env=dict(os.environ, **(env or {})))


class ScriptOnStandIns(unittest.TestCase):
    TINY = ["--build", FAKE_BUILD, "--train-steps", "100", "--episodes", "4", "--height", "12",
            "--width", "12", "--max-steps", "30"]

    def setUp(self):
        self.dir = tempfile.TemporaryDirectory()
        self.addCleanup(self.dir.cleanup)

    def assert_server_stopped(self, output):
        m = re.search(r"listening on tcp://127\.0\.0\.1:(\d+)", output)
        self.assertIsNotNone(m, output)
        with self.assertRaises(OSError):
            socket.create_connection(("127.0.0.1", int(m.group(1))), timeout=1).close()

    def test_end_to_end(self):
        out = os.path.join(self.dir.name, "results")
        r = run_script(self.TINY + ["--out", out])
        self.assertEqual(r.returncode, 0, r.stdout + r.stderr)
        for stage in ("programs", "server", "train", "eval", "report", "episodes"):
            self.assertRegex(r.stdout, rf"\[\d/6\] {stage}:")
        self.assertIn("[a2c] steps", r.stdout)  # the agents' progress is forwarded
        check_outputs(self, out, AGENTS, 4, films=AGENTS)
        self.assert_server_stopped(r.stdout)
        with open(os.path.join(out, "compare.md")) as f:
            md = f.read()
        self.assertIn("seeds 1000001..1000004", md)  # held out: disjoint from training 1..16

    def test_a_failing_stage_names_itself_and_its_command(self):
        r = run_script(self.TINY + ["--out", os.path.join(self.dir.name, "r")],
                       env={"FAKE_SVC_AGENT_FAIL": "eval:greedy"})
        self.assertEqual(r.returncode, 1, r.stdout + r.stderr)
        self.assertIn("stage 'eval greedy' failed: exit status 3", r.stderr)
        self.assertIn("command: " + os.path.join(FAKE_BUILD, "svc-agent") + " eval --algo greedy",
                      r.stderr)
        self.assertIn("injected failure", r.stderr)  # the end of its output
        self.assert_server_stopped(r.stdout)

    def test_missing_programs_and_bad_arguments(self):
        r = run_script(["--build", self.dir.name, "--out", os.path.join(self.dir.name, "r")])
        self.assertEqual(r.returncode, 1)
        self.assertIn("stage 'programs' failed: no executable svc-agent", r.stderr)
        r = run_script(["--episodes", "0"])
        self.assertEqual(r.returncode, 2)
        self.assertIn("--episodes must be at least 1", r.stderr)
        r = run_script(["--agents", "greedy,dqn"])
        self.assertEqual(r.returncode, 2)
        self.assertIn("unknown dqn", r.stderr)

    def test_a_subset_of_agents_without_learners(self):
        out = os.path.join(self.dir.name, "r")
        r = run_script(self.TINY + ["--out", out, "--agents", "greedy,random", "--no-film"])
        self.assertEqual(r.returncode, 0, r.stdout + r.stderr)
        self.assertNotIn("train:", r.stdout)
        check_outputs(self, out, ["random", "greedy"], 4)


if __name__ == "__main__":
    unittest.main()
