"""compare_agents end to end on the real svc-server and svc-agent, on a tiny budget and map:
every stage runs and every output parses, for the horizon task and for the full task (a
two-stage curriculum, the memory observation, STOP, deterministic evaluation).
Usage: test_compare_end_to_end.py BUILD_DIR OUT_DIR"""

import csv
import os
import re
import subprocess
import sys
import unittest

HERE = os.path.dirname(os.path.abspath(__file__))
SCRIPT = os.path.join(os.path.dirname(os.path.dirname(HERE)), "scripts", "compare_agents")
sys.path.insert(0, HERE)

from check_outputs import check_outputs, table  # noqa: E402

AGENTS = ["random", "greedy", "reinforce", "svc-a2c", "a2c"]
# The full task adds the compass follower, a baseline on the learners' observation.
FULL_AGENTS = ["random", "greedy", "compass", "reinforce", "svc-a2c", "a2c"]
BUILD, OUT = sys.argv[1], sys.argv[2]
EPISODES = 4


class EndToEnd(unittest.TestCase):
    def test_tiny_run(self):
        r = subprocess.run(
            ["/usr/bin/python3", SCRIPT, "--build", BUILD, "--out", OUT, "--train-steps", "2000",
             "--episodes", str(EPISODES), "--height", "12", "--width", "12", "--max-steps", "60",
             "--envs", "4", "--film-size", "12", "--film-steps", "20"],
            capture_output=True, text=True, timeout=600)
        self.assertEqual(r.returncode, 0, r.stdout[-4000:] + r.stderr[-4000:])
        films = [a for a in AGENTS if os.path.exists(os.path.join(OUT, f"episode_{a}.gif"))]
        check_outputs(self, OUT, AGENTS, EPISODES, films=films)
        # The planner sees a 12x12 map almost whole: it must clean most of the dirt, no walls.
        with open(os.path.join(OUT, "compare.csv"), newline="") as f:
            greedy = [row for row in csv.DictReader(f) if row["agent"] == "greedy"]
        self.assertTrue(all(float(row["collisions"]) == 0 for row in greedy))
        self.assertGreater(sum(float(row["dirt_cleaned"]) for row in greedy) / len(greedy), 0.5)

        with open(os.path.join(OUT, "compare.md")) as f:
            md = f.read()
        self.assertIn("the learners' actions sampled from the policy", md)

    def test_tiny_full_task(self):
        out = OUT + "_full"
        r = subprocess.run(
            ["/usr/bin/python3", SCRIPT, "--build", BUILD, "--out", out, "--task", "full",
             "--curriculum", "8x8:400,12x12:400", "--episodes", str(EPISODES), "--height", "12",
             "--width", "12", "--max-steps", "400", "--envs", "4", "--film-size", "10",
             "--film-steps", "20", "--deterministic"],
            capture_output=True, text=True, timeout=600)
        self.assertEqual(r.returncode, 0, r.stdout[-4000:] + r.stderr[-4000:])
        films = [a for a in FULL_AGENTS
                 if os.path.exists(os.path.join(out, f"episode_{a}.gif"))]
        check_outputs(self, out, FULL_AGENTS, EPISODES, films=films, extra_columns=["stopped"])

        lines = r.stdout.splitlines()
        for a in ("reinforce", "svc-a2c", "a2c"):
            # The stages in order, the second started after the first ended, from its
            # checkpoint, and the learning curve going on across them.
            first = lines.index(next(x for x in lines if f"train {a} stage 1/2: " in x))
            done = lines.index(next(x for x in lines if f"train {a} stage 1/2: done" in x))
            second = lines.index(next(x for x in lines if f"train {a} stage 2/2: " in x))
            self.assertLess(first, done)
            self.assertLess(done, second)
            self.assertIn("--height 8 --width 8", lines[first])
            self.assertIn("--height 12 --width 12", lines[second])
            stage1 = os.path.join(out, "models", f"{a}.stage1.ckpt")
            with open(os.path.join(out, "logs", f"train_{a}_stage_2of2.log")) as f:
                m = re.search(rf"resuming {re.escape(stage1)} at step (\d+)", f.read())
            self.assertIsNotNone(m, f"{a}'s second stage resumed the first's checkpoint")
            self.assertGreaterEqual(int(m.group(1)), 400)
            with open(os.path.join(out, f"train_{a}.csv"), newline="") as f:
                steps = [int(row["steps"]) for row in csv.DictReader(f)]
            self.assertEqual(steps, sorted(steps))
            self.assertGreaterEqual(steps[-1], 800)
            with open(os.path.join(out, "logs", f"eval_{a}.log")) as f:
                self.assertIn("actions: the most likely (--deterministic)", f.read())
        evals = {x.split(":")[1].split()[-1]: x for x in lines
                 if re.match(r"compare_agents: eval \S+: /", x)}
        self.assertIn("--set observation=memory", evals["a2c"])
        self.assertIn("--set memory_compass=1", evals["compass"])
        self.assertNotIn("observation=memory", evals["greedy"])

        with open(os.path.join(out, "compare.md")) as f:
            md = f.read()
        self.assertIn("the learners' actions the most likely (--deterministic)", md)
        self.assertRegex(md, r"\| &nbsp;&nbsp;train a2c stage 2/2 \(12x12 400 steps\) \| "
                             r"\d+\.\d \|")
        self.assertRegex(md, r"\| \*\*total\*\* \| \*\*\d+\.\d\*\* \|")
        # The planner never walks into a wall, so each of its episodes that ended before
        # max_steps is a STOP: the column must say so.
        with open(os.path.join(out, "compare.csv"), newline="") as f:
            greedy = [row for row in csv.DictReader(f) if row["agent"] == "greedy"]
        self.assertTrue(all(float(row["collisions"]) == 0 for row in greedy))
        share = sum(float(row["steps"]) < 400 for row in greedy) / len(greedy)
        self.assertGreater(share, 0)  # a 12x12 map is cleaned in 400 steps
        every = table(md, "agent | episodes")
        self.assertEqual(every[0][-1], "stopped")
        row = next(r for r in every if r[0] == "greedy")
        self.assertAlmostEqual(float(row[-1].split()[0]), share, places=3)


if __name__ == "__main__":
    unittest.main(argv=sys.argv[:1])
