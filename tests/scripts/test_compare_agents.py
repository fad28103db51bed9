"""compare_agents without a build: its statistics, tables and figure on synthetic episodes,
and the whole script on stand-in programs (tests/scripts/fake_build), including a stage that
fails and arguments that are wrong. Run with Debian's /usr/bin/python3."""

import csv
import json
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
from compare import plots, report, reproduction, stats  # noqa: E402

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
            rows += report.read_eval_csv(self.path(f"{a}.csv"), a,
                                         "" if a in ("random", "greedy") else 1)
        report.write_compare_csv(rows, self.path("compare.csv"))
        with open(self.path("compare.csv"), newline="") as f:
            table = list(csv.reader(f))
        # The eval CSV's metrics, in its order, after compare.csv's own columns.
        self.assertEqual(table[0], ["agent", "train_seed", "episode", "seed"] + METRICS)
        self.assertEqual(table[1][:4], ["random", "", "0", "100"])
        self.assertEqual(table[-1][:4], ["a2c", "1", "5", "105"])
        summary = report.summarize(rows, AGENTS)
        self.assertEqual(list(summary["greedy"]), METRICS)
        self.assertAlmostEqual(summary["greedy"]["dirt_cleaned"][0], 12.5 / 50)
        robust = report.robust_summary(rows, AGENTS)
        report.write_markdown(summary, self.path("compare.md"), {"maps": "synthetic"},
                              ["a note"], robust=robust, profiles=["profile_efficiency.png"])
        with open(self.path("compare.md")) as f:
            md = f.read()
        header = next(x for x in md.splitlines() if x.startswith("| agent | episodes |"))
        self.assertEqual(header, "| agent | episodes | " + " | ".join(METRICS) + " |")
        # Digits from the values: shares and rates three, counts one.
        greedy = next(x for x in md.splitlines() if x.startswith("| greedy | 6 |"))
        self.assertIn("| 0.250 ± ", greedy)  # dirt_cleaned
        self.assertIn("| 12.5 ± ", greedy)  # cleaned
        self.assertIn("| agent | runs | dirt_cleaned mean |", md)
        self.assertIn("[profile_efficiency.png](profile_efficiency.png)", md)
        log = self.path("train.csv")
        with open(log, "w") as f:
            f.write("steps,mean_return,dirt_cleaned\n0,-5,0.1\n100,-3,0.2\n200,nan,0.3\n")
        logs = {"a2c": [report.read_training_log(log)], "reinforce": [None]}
        self.assertEqual(logs["a2c"][0][0], [0.0, 100.0, 200.0])
        plots.plot_figure7(summary, logs, self.path("compare.png"), title="synthetic")
        plots.plot_profile(rows, AGENTS, "efficiency", self.path("profile_efficiency.png"))
        from PIL import Image
        for name in ("compare.png", "profile_efficiency.png"):
            with Image.open(self.path(name)) as im:
                self.assertEqual(im.format, "PNG")
                self.assertGreater(im.size[0], 400)

    def test_a_bad_eval_csv_is_a_clear_error(self):
        write_eval_csv(self.path("short.csv"), "a2c", 3, columns=["agent", "seed", "steps"])
        with self.assertRaisesRegex(report.ReportError, "no column dirt_cleaned, efficiency"):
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

    def test_several_training_seeds_and_whether_a_run_reproduced_another(self):
        out = os.path.join(self.dir.name, "results")
        args = self.TINY + ["--seeds", "3", "--agents", "random,greedy,reinforce,a2c"]
        r = run_script(args + ["--out", out, "--reference", os.path.join(self.dir.name, "no")])
        self.assertEqual(r.returncode, 0, r.stdout + r.stderr)
        agents = ["random", "greedy", "reinforce", "a2c"]
        check_outputs(self, out, agents, 4, films=agents, seeds=3)
        # Training seeds far apart, each run's copies (16) in a range of their own.
        with open(os.path.join(out, "compare.csv"), newline="") as f:
            seeds = sorted({int(x["train_seed"]) for x in csv.DictReader(f) if x["train_seed"]})
        self.assertEqual(seeds, [1, 10001, 20001])
        for a in ("reinforce", "a2c"):
            for seed in seeds:
                self.assertIn(f"--seed {seed} --save {out}/models/{a}.seed{seed}.ckpt", r.stdout)
                self.assertTrue(os.path.isfile(os.path.join(out, "eval", f"{a}.seed{seed}.csv")))
        with open(os.path.join(out, "compare.md")) as f:
            md = f.read()
        self.assertIn("3 runs (training seeds 1, 10001, 20001) of 16 copies each, seeds "
                      "1..16, 10001..10016, 20001..20016", md)
        # The stand-in's runs differ by their seed, so the learners' intervals are not points.
        a2c = next(x for x in md.splitlines() if x.startswith("| a2c | 3 |"))
        point, low, high = map(float, a2c.split("|")[3].replace("[", "").replace(
            "]", "").replace(",", "").split())
        self.assertLess(low, high)
        self.assertTrue(low <= point <= high)
        self.assertIn("reproduction: not checked: there is no "
                      + os.path.join(self.dir.name, "no", "compare.csv"), r.stdout)
        # The same settings again (films are not among them), into the reference itself:
        # it is read before it is written over.
        r = run_script(args + ["--out", out, "--reference", out, "--no-film"])
        self.assertEqual(r.returncode, 0, r.stdout + r.stderr)
        self.assertIn("reproduction: compare.csv is identical to "
                      + os.path.join(out, "compare.csv") + " (32 rows)", r.stdout)

    def test_a_learner_sampled_at_a_temperature_is_reported_beside_itself_at_1(self):
        out = os.path.join(self.dir.name, "results")
        r = run_script(self.TINY + ["--task", "full", "--no-compass", "--agents", "greedy,a2c",
                                    "--seeds", "2", "--no-film", "--out", out])
        self.assertEqual(r.returncode, 0, r.stdout + r.stderr)
        with open(os.path.join(out, "compare.csv"), newline="") as f:
            rows = list(csv.DictReader(f))
        scores = {}
        for x in rows:
            scores.setdefault(x["agent"], []).append(float(x["dirt_cleaned"]))
        self.assertEqual(sorted(scores), ["a2c", "a2c at T 1", "greedy"])
        self.assertEqual(len(scores["a2c at T 1"]), len(scores["a2c"]))  # 2 runs x 4 maps
        self.assertNotEqual(scores["a2c at T 1"], scores["a2c"])
        with open(os.path.join(out, "compare.md")) as f:
            md = f.read()
        for row in ("| a2c | 2 |", "| a2c at T 1 | 2 |", "| a2c at T 1 | 8 |"):
            self.assertIn(row, md)  # both tables: over runs, and every metric
        self.assertIn("a2c's at temperature 1.4 (its LEARNERS row; training at 1), and at 1 "
                      "as 'a2c at T 1'", md)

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


class Reproduction(unittest.TestCase):
    """The verdict on a made-up reference: identical, rows that differ, other settings."""

    SETTINGS = {"task": "horizon", "episodes": 2, "seeds": 1,
                "trainings": {"a2c": {"envs": 16, "stages": [[100, 100, 6000000]]}}}
    ROWS = [["agent", "train_seed", "episode", "seed", "dirt_cleaned"],
            ["greedy", "", "0", "1000001", "0.5"], ["greedy", "", "1", "1000002", "0.25"],
            ["a2c", "1", "0", "1000001", "0.125"], ["a2c", "1", "1", "1000002", "0.375"]]

    def setUp(self):
        self.dir = tempfile.TemporaryDirectory()
        self.addCleanup(self.dir.cleanup)
        self.ref = os.path.join(self.dir.name, "ref")
        os.makedirs(self.ref)
        self.write(os.path.join(self.ref, "compare.csv"), self.ROWS)
        reproduction.write_settings(self.ref, self.SETTINGS, "scripts/compare_agents")
        self.mine = os.path.join(self.dir.name, "compare.csv")

    def write(self, path, rows):
        with open(path, "w", newline="") as f:
            csv.writer(f).writerows(rows)

    def verdict(self, rows, settings=None):
        self.write(self.mine, rows)
        return reproduction.verdict(self.mine, settings or self.SETTINGS,
                                    reproduction.load(self.ref))

    def test_identical(self):
        self.assertTrue(self.verdict(self.ROWS).endswith("is identical to "
                                                         f"{self.ref}/compare.csv (4 rows)"))

    def test_rows_that_differ_are_counted(self):
        rows = [list(r) for r in self.ROWS]
        rows[3][4] = "0.126"  # a value
        self.assertTrue(self.verdict(rows).endswith("differs from "
                                                    f"{self.ref}/compare.csv in 1 row of 4"))
        rows = rows[:-1]  # and a missing row
        self.assertTrue(self.verdict(rows).endswith("in 2 rows of 4"))
        other_columns = [r[:-1] for r in self.ROWS]
        self.assertTrue(self.verdict(other_columns).endswith("in 4 rows of 4"))

    def test_other_settings_are_not_comparable(self):
        settings = json.loads(json.dumps(self.SETTINGS))
        settings["episodes"] = 100
        settings["trainings"]["a2c"]["envs"] = 8
        text = self.verdict(self.ROWS, settings)
        self.assertIn("not comparable with " + os.path.join(self.ref, "compare.csv"), text)
        self.assertIn("episodes 100 here, 2 there", text)
        self.assertIn("the training plans of a2c differ", text)

    def test_a_reference_without_its_settings_is_not_guessed(self):
        os.remove(os.path.join(self.ref, "compare.settings.json"))
        text = self.verdict(self.ROWS)
        self.assertIn("not checked", text)
        self.assertIn("has no compare.settings.json beside it", text)


if __name__ == "__main__":
    unittest.main()
