"""Checks that compare_agents' outputs parse and hold plausible values; shared by the test
on stub programs and the end-to-end test on the real ones."""

import csv
import math
import os

EPISODE_COLUMNS = ["agent", "episode", "seed", "cleaned", "dirt_left", "initial_dirt", "steps",
                   "dirt_cleaned", "efficiency", "wasted_moves", "heavy_entries", "collisions",
                   "coverage", "return"]
SUMMARY_COLUMNS = ["return", "dirt_cleaned", "efficiency", "wasted_moves", "heavy_entries",
                   "collisions", "coverage", "steps"]


def check_outputs(test, out, agents, episodes, films=(), extra_columns=()):
    """`test` is a unittest.TestCase; `films` the agents whose GIF must exist;
    `extra_columns` the summary's columns beyond SPEC's (the full task's `stopped`)."""
    # compare.csv: the columns, one row per episode and agent, values in their ranges.
    with open(os.path.join(out, "compare.csv"), newline="") as f:
        reader = csv.DictReader(f)
        test.assertEqual(reader.fieldnames, EPISODE_COLUMNS)
        rows = list(reader)
    for a in agents:
        mine = [r for r in rows if r["agent"] == a]
        test.assertEqual(len(mine), episodes, f"episodes of {a} in compare.csv")
        seeds = [r["seed"] for r in mine]
        test.assertEqual(len(set(seeds)), episodes, f"{a}: one map per episode")
    test.assertEqual({r["agent"] for r in rows}, set(agents))
    by_agent_seeds = {a: sorted(r["seed"] for r in rows if r["agent"] == a) for a in agents}
    test.assertEqual(len({tuple(s) for s in by_agent_seeds.values()}), 1,
                     "every agent is evaluated on the same maps")
    for r in rows:
        v = {k: float(r[k]) for k in EPISODE_COLUMNS if k != "agent"}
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

    # compare.md: a table row for every agent with a cell for every summary metric.
    with open(os.path.join(out, "compare.md")) as f:
        md = f.read()
    header = next(line for line in md.splitlines() if line.startswith("| agent |"))
    test.assertEqual([c.strip() for c in header.strip("|").split("|")],
                     ["agent", "episodes"] + SUMMARY_COLUMNS + list(extra_columns))
    for a in agents:
        line = next((x for x in md.splitlines() if x.startswith(f"| {a} |")), None)
        test.assertIsNotNone(line, f"compare.md has a row for {a}")
        cells = [c.strip() for c in line.strip("|").split("|")]
        test.assertEqual(len(cells), 2 + len(SUMMARY_COLUMNS) + len(extra_columns))
        test.assertEqual(int(cells[1]), episodes)
        dirt = float(cells[2 + SUMMARY_COLUMNS.index("dirt_cleaned")].split()[0])
        test.assertGreaterEqual(dirt, 0.0)
        test.assertLessEqual(dirt, 1.0)

    # compare.png: an image that opens, of a readable size; the films likewise.
    from PIL import Image

    with Image.open(os.path.join(out, "compare.png")) as im:
        im.load()
        test.assertEqual(im.format, "PNG")
        test.assertGreater(im.size[0], 400)
        test.assertGreater(im.size[1], 300)
    for a in films:
        with Image.open(os.path.join(out, f"episode_{a}.gif")) as im:
            test.assertEqual(im.format, "GIF")
            test.assertGreaterEqual(getattr(im, "n_frames", 1), 1)
