"""compare_agents end to end on the real svc-server and svc-agent, on a tiny budget and map:
every stage runs and every output parses. Usage: test_compare_end_to_end.py BUILD_DIR OUT_DIR"""

import os
import subprocess
import sys
import unittest

HERE = os.path.dirname(os.path.abspath(__file__))
SCRIPT = os.path.join(os.path.dirname(os.path.dirname(HERE)), "scripts", "compare_agents")
sys.path.insert(0, HERE)

from check_outputs import check_outputs  # noqa: E402

AGENTS = ["random", "greedy", "reinforce", "svc-a2c", "a2c"]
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
        import csv
        with open(os.path.join(OUT, "compare.csv"), newline="") as f:
            greedy = [row for row in csv.DictReader(f) if row["agent"] == "greedy"]
        self.assertTrue(all(float(row["collisions"]) == 0 for row in greedy))
        self.assertGreater(sum(float(row["dirt_cleaned"]) for row in greedy) / len(greedy), 0.5)


if __name__ == "__main__":
    unittest.main(argv=sys.argv[:1])
