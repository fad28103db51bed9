"""compare_agents' budgets and tasks: what the LEARNERS table, --train-steps, --curriculum,
--task full and --deterministic put on the svc-agent command lines (the plan of a --dry-run,
on the real build when one is given, else on the stand-ins), how a curriculum's stages are
scaled, and the STOP share from a made-up evaluation CSV.

Usage: test_compare_budgets.py [BUILD_DIR]   (Debian's /usr/bin/python3)"""

import csv
import os
import subprocess
import sys
import tempfile
import unittest

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(os.path.dirname(HERE))
SCRIPT = os.path.join(ROOT, "scripts", "compare_agents")
sys.path.insert(0, os.path.join(ROOT, "scripts"))

from compare import report  # noqa: E402
from compare.budgets import Budget, Stage, parse_curriculum, plan  # noqa: E402

BUILD = sys.argv[1] if len(sys.argv) > 1 else os.path.join(HERE, "fake_build")


def dry_run(*args):
    """{stage: argv list} of the commands a --dry-run prints, in order."""
    r = subprocess.run(["/usr/bin/python3", SCRIPT, "--build", BUILD, "--dry-run",
                        "--out", tempfile.gettempdir(), *args],
                       capture_output=True, text=True, timeout=60)
    if r.returncode != 0:
        raise AssertionError(r.stdout + r.stderr)
    commands = {}
    for line in r.stdout.splitlines():
        stage, sep, command = line.partition(": ")
        if sep and stage.split()[0] in ("train", "eval"):
            commands[stage] = command.split()
    return commands


def value(argv, flag):
    """The value after the one occurrence of flag; None if absent."""
    found = [argv[i + 1] for i, x in enumerate(argv[:-1]) if x == flag]
    assert len(found) <= 1, (flag, argv)
    return found[0] if found else None


def values(argv, flag):
    return [argv[i + 1] for i, x in enumerate(argv[:-1]) if x == flag]


def load_script_table():
    """The script's LEARNERS table, read from the script itself."""
    import importlib.machinery
    import importlib.util
    loader = importlib.machinery.SourceFileLoader("compare_agents_script", SCRIPT)
    spec = importlib.util.spec_from_loader(loader.name, loader)
    module = importlib.util.module_from_spec(spec)
    loader.exec_module(module)
    return module


class Plans(unittest.TestCase):
    def test_a_budget_without_stages_trains_on_the_evaluation_maps(self):
        stages, envs = plan(Budget(steps=5000, envs=8), 100, 100)
        self.assertEqual((stages, envs), ([Stage(100, 100, 5000)], 8))
        stages, envs = plan(Budget(steps=5000, envs=8), 100, 100, train_steps=700, envs=4)
        self.assertEqual((stages, envs), ([Stage(100, 100, 700)], 4))

    def test_train_steps_keep_each_stages_share(self):
        budget = Budget(stages=[Stage(16, 16, 1000), Stage(32, 32, 3000)], envs=16)
        self.assertEqual(plan(budget, 100, 100)[0], [Stage(16, 16, 1000), Stage(32, 32, 3000)])
        self.assertEqual(plan(budget, 100, 100, train_steps=400)[0],
                         [Stage(16, 16, 100), Stage(32, 32, 300)])
        # No stage is left without a step of every copy.
        self.assertEqual(plan(budget, 100, 100, train_steps=20)[0],
                         [Stage(16, 16, 16), Stage(32, 32, 16)])
        # --curriculum none: the whole budget on the evaluation's maps.
        self.assertEqual(plan(budget, 50, 60, stages=())[0], [Stage(50, 60, 4000)])

    def test_a_stages_own_parameters_come_after_the_budgets_and_survive_scaling(self):
        budget = Budget(stages=[Stage(16, 16, 1000), Stage(32, 32, 3000, ["ent_coef=0.01"])],
                        envs=16, params=["ent_coef=0.02", "n_steps=16"])
        scaled = plan(budget, 100, 100, train_steps=400)[0]
        self.assertEqual(scaled, [Stage(16, 16, 100), Stage(32, 32, 300, ("ent_coef=0.01",))])
        self.assertEqual(str(scaled[1]), "32x32 300 steps (ent_coef=0.01)")
        script = load_script_table()
        args = script.parse_args(["--task", "full", "--agents", "a2c", "--out",
                                  tempfile.gettempdir()])
        training = script.Training("a2c", budget, args, "svc-agent", ["tcp://127.0.0.1:1"],
                                   tempfile.gettempdir(), 1)
        first, last = (t.command for t in training.tasks)
        self.assertEqual(values(first, "--param"), ["ent_coef=0.02", "n_steps=16"])
        # svc-agent takes the last value a name is given: the stage's.
        self.assertEqual(values(last, "--param"), ["ent_coef=0.02", "n_steps=16",
                                                   "ent_coef=0.01"])
        settings = script.result_settings(args, [training])["trainings"]["a2c"]["stages"]
        self.assertEqual(settings, [[16, 16, 1000], [32, 32, 3000, ["ent_coef=0.01"]]])

    def test_curriculum_text(self):
        self.assertEqual(parse_curriculum("8x8:100, 12x16:200"),
                         (Stage(8, 8, 100), Stage(12, 16, 200)))
        self.assertEqual(parse_curriculum("none"), ())
        for bad in ("8x8", "8:100", "8x8:ten", "0x8:100"):
            with self.assertRaises(ValueError):
                parse_curriculum(bad)
        with self.assertRaises(ValueError):
            Budget(steps=10, stages=[Stage(8, 8, 10)])
        for bad in (0, -1.5):
            with self.assertRaises(ValueError):
                Budget(steps=10, temperature=bad)


class StopShare(unittest.TestCase):
    """Episodes of a made-up CSV whose ends are known: STOP, a wall, truncation."""

    def rows(self, episodes):
        path = os.path.join(self.dir.name, "eval.csv")
        with open(path, "w", newline="") as f:
            w = csv.writer(f)
            w.writerow(["agent", "seed", "cleaned", "dirt_left", "initial_dirt", "steps",
                        "dirt_cleaned", "efficiency", "wasted_moves", "heavy_entries",
                        "collisions", "coverage", "return"])
            for k, (steps, collisions) in enumerate(episodes):
                w.writerow(["a2c", 10 + k, 5, 5, 10, steps, 0.5, 5 / steps, steps - 5, 0,
                            collisions, 0.2, 1.0])
        return report.read_eval_csv(path, "a2c")

    def setUp(self):
        self.dir = tempfile.TemporaryDirectory()
        self.addCleanup(self.dir.cleanup)

    def test_terminate_mode(self):
        # STOP at 120, a wall at 300 (its one collision ended it), truncated, STOP at 40.
        rows = self.rows([(120, 0), (300, 1), (1000, 0), (40, 0)])
        flags = [report.ended_by_stop(r, 1000, "terminate") for r in rows]
        self.assertEqual(flags, [1.0, 0.0, 0.0, 1.0])
        summary = report.summarize(report.with_stop_share(rows, 1000, "terminate"), ["a2c"])
        self.assertEqual(list(summary["a2c"]), report.episode_metrics(rows) + [report.STOP_METRIC])
        mean, half, n = summary["a2c"][report.STOP_METRIC]
        self.assertEqual((mean, n), (0.5, 4))
        # Student's t with 3 degrees of freedom over 1, 0, 0, 1: sd = sqrt(1/3).
        self.assertAlmostEqual(half, 3.182 * (1 / 3) ** 0.5 / 2, places=3)
        self.assertIn("| 0.500 ± 0.919 |", report.markdown_table(summary))

    def test_bump_mode(self):
        # With bumps collisions never end an episode: ending early is a STOP.
        rows = self.rows([(120, 7), (1000, 0), (1000, 30)])
        self.assertEqual([report.ended_by_stop(r, 1000, "bump") for r in rows], [1.0, 0.0, 0.0])


class CommandLines(unittest.TestCase):
    """The plan a --dry-run prints is the commands the run starts (the same code builds
    them): checked here against the script's own LEARNERS table."""

    @classmethod
    def setUpClass(cls):
        cls.script = load_script_table()

    def test_the_table_reaches_the_training_commands(self):
        commands = dry_run()
        for name, budget in self.script.LEARNERS["horizon"].items():
            argv = commands[f"train {name}"]
            self.assertEqual(value(argv, "--steps"), str(budget.steps))
            self.assertEqual(value(argv, "--envs"), str(budget.envs))
            self.assertEqual(values(argv, "--param"), list(budget.params))
            self.assertEqual(values(argv, "--set"), list(budget.sets))
            self.assertEqual((value(argv, "--max-steps"), value(argv, "--collision")),
                             ("1000", "bump"))
        # One after the other by default, the slowest first.
        self.assertEqual([s for s in commands if s.startswith("train")],
                         ["train svc-a2c", "train reinforce", "train a2c"])

    def test_train_steps_and_envs_replace_every_learners(self):
        commands = dry_run("--train-steps", "1234", "--envs", "3", "--agents", "a2c,reinforce")
        self.assertEqual(sorted(s for s in commands if s.startswith("train")),
                         ["train a2c", "train reinforce"])
        for name in ("a2c", "reinforce"):
            argv = commands[f"train {name}"]
            self.assertEqual((value(argv, "--steps"), value(argv, "--envs")), ("1234", "3"))
            self.assertEqual(values(argv, "--param"),
                             list(self.script.LEARNERS["horizon"][name].params))

    def test_full_task_learners_and_baselines(self):
        commands = dry_run("--task", "full")
        for name in ("reinforce", "svc-a2c", "a2c"):
            trains = [argv for s, argv in commands.items() if s.startswith(f"train {name}")]
            self.assertTrue(trains)
            for argv in trains:
                self.assertEqual((value(argv, "--collision"), value(argv, "--max-steps")),
                                 ("terminate", "20000"))
                self.assertIn("observation=memory", values(argv, "--set"))
                self.assertIn("with_stop=1", values(argv, "--param"))
            # Evaluated as trained: the memory observation (the checkpoint keeps with_stop).
            argv = commands[f"eval {name}"]
            self.assertIn("observation=memory", values(argv, "--set"))
            self.assertEqual((value(argv, "--collision"), value(argv, "--max-steps"),
                              value(argv, "--episodes"), value(argv, "--height")),
                             ("terminate", "20000", "100", "100"))
        for name in ("greedy", "random"):
            argv = commands[f"eval {name}"]
            self.assertEqual(values(argv, "--set") + values(argv, "--param"), [])
            self.assertEqual((value(argv, "--collision"), value(argv, "--max-steps")),
                             ("terminate", "20000"))
        seeds = {value(argv, "--seed") for s, argv in commands.items() if s.startswith("eval")}
        self.assertEqual(len(seeds), 1)  # the same held-out maps for all

    def test_no_compass_removes_the_compass_from_learners_and_agents(self):
        with_compass = dry_run("--task", "full")
        self.assertIn("eval compass", with_compass)
        self.assertIn("compass_prior=3", values(with_compass["train a2c"], "--param"))
        commands = dry_run("--task", "full", "--no-compass")
        self.assertNotIn("eval compass", commands)
        for name in ("reinforce", "svc-a2c", "a2c"):
            runs = [argv for s, argv in commands.items()
                    if s.startswith((f"train {name}", f"eval {name}"))]
            self.assertTrue(runs)
            for argv in runs:
                sets, params = values(argv, "--set"), values(argv, "--param")
                self.assertIn("observation=memory", sets)
                self.assertIn("memory_compass=0", sets)
                self.assertNotIn("memory_compass=1", sets)
                self.assertFalse([p for p in params if p.startswith("compass_prior")], argv)
        for args, message in ((["--no-compass"], "only the full task"),
                              (["--task", "full", "--no-compass", "--agents", "compass,a2c"],
                               "which --no-compass removes")):
            r = subprocess.run(["/usr/bin/python3", SCRIPT, "--dry-run", *args],
                               capture_output=True, text=True, timeout=60)
            self.assertEqual(r.returncode, 2, r.stderr)
            self.assertIn(message, r.stderr)

    def test_a_curriculum_runs_its_stages_in_order_each_from_the_last(self):
        commands = dry_run("--task", "full", "--agents", "a2c", "--curriculum",
                           "8x8:100,12x12:200,16x16:300")
        stages = [s for s in commands if s.startswith("train a2c")]
        self.assertEqual(stages, ["train a2c stage 1/3", "train a2c stage 2/3",
                                  "train a2c stage 3/3"])
        argvs = [commands[s] for s in stages]
        self.assertEqual([(value(a, "--height"), value(a, "--width")) for a in argvs],
                         [("8", "8"), ("12", "12"), ("16", "16")])
        # --steps is the run's total: a resumed run goes on to it.
        self.assertEqual([value(a, "--steps") for a in argvs], ["100", "300", "600"])
        self.assertIsNone(value(argvs[0], "--resume"))
        for before, after in zip(argvs, argvs[1:]):
            self.assertEqual(value(after, "--resume"), value(before, "--save"))
            self.assertEqual(value(after, "--log"), value(before, "--log"))
        self.assertEqual(value(commands["eval a2c"], "--load"), value(argvs[-1], "--save"))
        # The default full-task curriculum is the table's, scaled by --train-steps.
        commands = dry_run("--task", "full", "--agents", "a2c", "--train-steps", "1000")
        table = self.script.LEARNERS["full"]["a2c"].stages
        total = sum(s.steps for s in table)
        steps = [int(value(argv, "--steps")) for s, argv in commands.items()
                 if s.startswith("train a2c")]
        expected, done = [], 0
        for s in table:
            done += round(1000 * s.steps / total)
            expected.append(done)
        self.assertEqual(steps, expected)

    def test_training_runs_get_seed_ranges_of_their_own(self):
        commands = dry_run("--seeds", "3", "--agents", "greedy,a2c,reinforce")
        stride = self.script.TRAIN_SEED_STRIDE
        trains = {s: argv for s, argv in commands.items() if s.startswith("train")}
        self.assertEqual(sorted(trains), sorted(f"train {a} seed {1 + k * stride}"
                                                for a in ("a2c", "reinforce") for k in range(3)))
        copies = []
        for argv in trains.values():
            seed, envs = int(value(argv, "--seed")), int(value(argv, "--envs"))
            copies.append(range(seed, seed + envs))
            # Each run evaluated from its own checkpoint.
            algo = value(argv, "--algo")
            self.assertEqual(value(commands[f"eval {algo} seed {seed}"], "--load"),
                             value(argv, "--save"))
        # Copy i of a handle made with seed s plays seed s + i: a run's copies never share a
        # seed with another run of the same learner, nor any copy an evaluation map.
        for algo in ("a2c", "reinforce"):
            mine = [set(range(int(value(a, "--seed")), int(value(a, "--seed"))
                              + int(value(a, "--envs"))))
                    for s, a in trains.items() if value(a, "--algo") == algo]
            self.assertEqual(len(set.union(*mine)), sum(len(m) for m in mine))
        eval_seed = int(value(commands["eval greedy"], "--seed"))
        self.assertTrue(all(c.stop <= eval_seed for c in copies))
        self.assertEqual(len({value(a, "--seed") for s, a in commands.items()
                              if s.startswith("eval")}), 1)

    def test_too_many_seeds_or_copies_are_clear_errors(self):
        for args, message in ((["--seeds", "0"], "--seeds must be at least 1"),
                              (["--seeds", "101"], "would reach the evaluation's"),
                              (["--envs", "10001"], "--envs must be at most 10000")):
            r = subprocess.run(["/usr/bin/python3", SCRIPT, "--dry-run", *args],
                               capture_output=True, text=True, timeout=60)
            self.assertEqual(r.returncode, 2, r.stderr)
            self.assertIn(message, r.stderr)

    def test_untrained_evaluates_each_learner_without_a_checkpoint_on_the_same_maps(self):
        plain = dry_run("--task", "full", "--no-compass")
        self.assertFalse([s for s in plain if s.endswith("untrained")])
        commands = dry_run("--task", "full", "--no-compass", "--untrained")
        table = load_script_table().LEARNERS["full-no-compass"]
        for name, budget in table.items():
            trained, untrained = commands[f"eval {name}"], commands[f"eval {name} untrained"]
            self.assertIsNone(value(untrained, "--load"))
            self.assertIsNotNone(value(trained, "--load"))
            self.assertEqual(values(untrained, "--set"), list(budget.sets))
            self.assertEqual(values(untrained, "--param"), list(budget.params))
            for flag in ("--seed", "--episodes", "--envs", "--height", "--max-steps"):
                self.assertEqual(value(untrained, flag), value(trained, flag), flag)
        self.assertNotIn("eval random untrained", commands)

    def test_deterministic_reaches_the_learners_evaluations_only(self):
        plain = dry_run("--agents", "greedy,a2c")
        self.assertNotIn("--deterministic", plain["eval a2c"])
        chosen = dry_run("--agents", "greedy,a2c", "--deterministic")
        self.assertIn("--deterministic", chosen["eval a2c"])
        self.assertNotIn("--deterministic", chosen["eval greedy"])

    def test_a_row_sampled_at_a_temperature_is_also_evaluated_at_1_on_the_same_runs(self):
        table = load_script_table().LEARNERS
        hot = {(task, a): b.temperature for task, rows in table.items()
               for a, b in rows.items() if b.temperature != 1}
        self.assertIn(("full-no-compass", "a2c"), hot)  # the row this is for
        commands = dry_run("--task", "full", "--no-compass", "--seeds", "2", "--untrained")
        for seed in ("1", "10001"):
            tuned = commands[f"eval a2c seed {seed}"]
            at_one = commands[f"eval a2c seed {seed} at T 1"]
            self.assertEqual(float(value(tuned, "--temperature")),
                             hot["full-no-compass", "a2c"])
            self.assertIsNone(value(at_one, "--temperature"))
            self.assertEqual(value(at_one, "--load"), value(tuned, "--load"))
            self.assertNotEqual(value(at_one, "--csv"), value(tuned, "--csv"))
            for flag in ("--seed", "--episodes", "--height", "--max-steps"):
                self.assertEqual(value(at_one, flag), value(tuned, flag), flag)
        # The untrained learner acts as the trained one's row says.
        self.assertEqual(float(value(commands["eval a2c untrained"], "--temperature")),
                         hot["full-no-compass", "a2c"])
        for name in ("reinforce", "svc-a2c"):
            if ("full-no-compass", name) not in hot:
                self.assertNotIn(f"eval {name} seed 1 at T 1", commands)
                self.assertIsNone(value(commands[f"eval {name} seed 1"], "--temperature"))
        # --deterministic: the most likely action for every learner, no temperature, no T 1 row.
        argmax = dry_run("--task", "full", "--no-compass", "--deterministic")
        self.assertNotIn("eval a2c at T 1", argmax)
        self.assertIn("--deterministic", argmax["eval a2c"])
        self.assertIsNone(value(argmax["eval a2c"], "--temperature"))

    def test_bad_budget_flags_are_clear_errors(self):
        for args, message in ((["--curriculum", "8x8"], "is not HEIGHTxWIDTH:STEPS"),
                              (["--train-steps", "0"], "--train-steps must be at least 1"),
                              (["--task", "short"], "invalid choice")):
            r = subprocess.run(["/usr/bin/python3", SCRIPT, "--dry-run", *args],
                               capture_output=True, text=True, timeout=60)
            self.assertEqual(r.returncode, 2, r.stderr)
            self.assertIn(message, r.stderr)


if __name__ == "__main__":
    unittest.main(argv=sys.argv[:1])
