"""Checks that compare_agents' outputs parse and hold plausible values; shared by the test
on stub programs, the end-to-end test on the real ones and the cluster test."""

import csv
import json
import math
import os

ID_COLUMNS = ["agent", "train_seed", "episode", "seed"]
LEARNERS = ("reinforce", "svc-a2c", "a2c", "ppo")


def eval_metrics(out):
    """The metric columns svc-agent eval --csv wrote (every file has the same)."""
    headers = set()
    for name in sorted(os.listdir(os.path.join(out, "eval"))):
        with open(os.path.join(out, "eval", name), newline="") as f:
            headers.add(tuple(next(csv.reader(f))))
    assert len(headers) == 1, headers
    return [c for c in headers.pop() if c not in ("agent", "seed")]


def table(md, first_header):
    """The rows of the Markdown table whose header starts with `first_header`, as lists of
    cells, the header first."""
    lines = md.splitlines()
    start = next(i for i, x in enumerate(lines) if x.startswith(f"| {first_header} |"))
    rows = []
    for line in lines[start:]:
        if not line.startswith("|"):
            break
        if not line.startswith("|---"):
            rows.append([c.strip() for c in line.strip("|").split("|")])
    return rows


def check_outputs(test, out, agents, episodes, films=(), extra_columns=(), seeds=1):
    """`test` is a unittest.TestCase; `films` the agents whose GIF must exist;
    `extra_columns` the summary's columns beyond the world's metrics (the full task's `stopped`); `seeds`
    the training runs of every learner."""
    metrics = eval_metrics(out)
    for spec_metric in ("cleaned", "dirt_left", "initial_dirt", "steps", "dirt_cleaned",
                        "efficiency", "wasted_moves", "heavy_entries", "collisions", "coverage",
                        "return"):
        test.assertIn(spec_metric, metrics)
    # compare.csv: the columns, one row per episode, agent and training run, values in their
    # ranges.
    with open(os.path.join(out, "compare.csv"), newline="") as f:
        reader = csv.DictReader(f)
        test.assertEqual(reader.fieldnames, ID_COLUMNS + metrics)
        rows = list(reader)
    runs = {}
    for a in agents:
        mine = [r for r in rows if r["agent"] == a]
        runs[a] = sorted({r["train_seed"] for r in mine})
        if a in LEARNERS:
            test.assertEqual(len(runs[a]), seeds, f"training runs of {a}")
            test.assertTrue(all(s.isdigit() for s in runs[a]), runs[a])
        else:
            test.assertEqual(runs[a], [""], f"{a} does not train")
        for s in runs[a]:
            run = [r for r in mine if r["train_seed"] == s]
            test.assertEqual(len(run), episodes, f"episodes of {a} run {s} in compare.csv")
            test.assertEqual([int(r["episode"]) for r in run], list(range(episodes)))
            test.assertEqual(len({r["seed"] for r in run}), episodes, f"{a}: one map an episode")
    test.assertEqual({r["agent"] for r in rows}, set(agents))
    maps = {(r["agent"], r["train_seed"]): [] for r in rows}
    for r in rows:
        maps[r["agent"], r["train_seed"]].append(r["seed"])
    test.assertEqual(len({tuple(m) for m in maps.values()}), 1,
                     "every agent and run is evaluated on the same maps")
    learner_seeds = {s for a in agents if a in LEARNERS for s in runs[a]}
    if learner_seeds:
        for a in agents:
            if a in LEARNERS:
                test.assertEqual(set(runs[a]), learner_seeds, "the same training seeds for all")
    for r in rows:
        v = {k: float(r[k]) for k in ["episode", "seed"] + metrics}
        for k, x in v.items():
            test.assertTrue(math.isfinite(x), f"{k} = {x}")
        test.assertGreaterEqual(v["dirt_cleaned"], 0.0)
        test.assertLessEqual(v["dirt_cleaned"], 1.0)
        test.assertGreaterEqual(v["efficiency"], 0.0)
        test.assertLessEqual(v["efficiency"], 1.0)
        test.assertGreaterEqual(v["coverage"], 0.0)
        test.assertLessEqual(v["coverage"], 1.0)
        test.assertGreaterEqual(v["steps"], 1)
        test.assertLessEqual(v["cleaned"], v["initial_dirt"])
        test.assertEqual(v["cleaned"] + v["dirt_left"], v["initial_dirt"])
        for k in ("wasted_moves", "heavy_entries", "collisions"):
            test.assertGreaterEqual(v[k], 0)
            test.assertLessEqual(v[k], v["steps"])
        if v["initial_dirt"] > 0:
            test.assertAlmostEqual(v["dirt_cleaned"], v["cleaned"] / v["initial_dirt"], places=5)
        test.assertAlmostEqual(v["efficiency"], v["cleaned"] / v["steps"], places=5)

    # compare.md: the table of every metric, a row for every agent with a cell for each of
    # the eval CSV's metrics; the table over training runs, a row for every agent.
    with open(os.path.join(out, "compare.md")) as f:
        md = f.read()
    every = table(md, "agent | episodes")
    test.assertEqual(every[0], ["agent", "episodes"] + metrics + list(extra_columns))
    for a in agents:
        cells = next((r for r in every[1:] if r[0] == a), None)
        test.assertIsNotNone(cells, f"compare.md has a row for {a}")
        test.assertEqual(len(cells), 2 + len(metrics) + len(extra_columns))
        test.assertEqual(int(cells[1]), episodes * len(runs[a]))
        dirt = float(cells[2 + metrics.index("dirt_cleaned")].split()[0])
        test.assertGreaterEqual(dirt, 0.0)
        test.assertLessEqual(dirt, 1.0)
    robust = table(md, "agent | runs")
    test.assertEqual(robust[0][:5], ["agent", "runs", "dirt_cleaned mean", "dirt_cleaned IQM",
                                     "dirt_cleaned: worst – best run"])
    test.assertEqual([r[0] for r in robust[1:]], list(agents))
    for r in robust[1:]:
        test.assertEqual(int(r[1]), len(runs[r[0]]))
        # The mean over runs equals the mean of compare.csv's rows of the agent.
        mine = [float(x["dirt_cleaned"]) for x in rows if x["agent"] == r[0]]
        test.assertAlmostEqual(float(r[2].split()[0]), sum(mine) / len(mine), places=3)
    if "greedy" in agents and learner_seeds:
        improvement = table(md, "learner | runs")
        test.assertEqual(improvement[0][2:], ["P(dirt_cleaned > greedy)",
                                              "P(efficiency > greedy)"])
        test.assertEqual([r[0] for r in improvement[1:]], [a for a in agents if a in LEARNERS])
        for r in improvement[1:]:
            for cell in r[2:]:
                test.assertTrue(0 <= float(cell.split()[0]) <= 1, cell)

    # The settings record beside compare.csv, and the record of every program run.
    with open(os.path.join(out, "compare.settings.json")) as f:
        settings = json.load(f)["settings"]
    test.assertEqual((settings["episodes"], settings["seeds"]), (episodes, seeds))
    with open(os.path.join(out, "tasks.csv"), newline="") as f:
        tasks = list(csv.DictReader(f))
    test.assertEqual(sorted(tasks[0]), sorted(["task", "worker", "start", "seconds", "attempts"]))
    names = [t["task"] for t in tasks]
    test.assertEqual(len(names), len(set(names)), "each task recorded once")
    evals = sorted(n for n in names if n.startswith("eval "))
    test.assertEqual(len(evals), sum(len(runs[a]) for a in agents))
    for t in tasks:
        test.assertGreaterEqual(int(t["attempts"]), 1)
        test.assertGreaterEqual(float(t["seconds"]), 0)

    # compare.png and the profiles: images that open, of a readable size; the films likewise.
    from PIL import Image

    for name in ("compare.png", "profile_dirt_cleaned.png", "profile_efficiency.png"):
        with Image.open(os.path.join(out, name)) as im:
            im.load()
            test.assertEqual(im.format, "PNG")
            test.assertGreater(im.size[0], 400)
            test.assertGreater(im.size[1], 300)
    for a in films:
        with Image.open(os.path.join(out, f"episode_{a}.gif")) as im:
            test.assertEqual(im.format, "GIF")
            test.assertGreaterEqual(getattr(im, "n_frames", 1), 1)
