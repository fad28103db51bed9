"""The comparison's tables: every episode of every agent in one CSV, and the summary in
Markdown (mean and 95 % interval of each of SPEC.md's episode metrics, per agent)."""

import csv
import math

from .stats import mean_ci95

# SPEC.md's episode metrics are whatever columns `svc-agent eval --csv` writes after `agent`
# and `seed`: svc-agent takes them from svc.proto, so a new metric needs no change here.
ID_COLUMNS = ("agent", "seed")
# The summary's columns, in the paper's order of importance: what it earned, how much of the
# dirt it cleaned, with how many steps, and what it wasted on the way.
SUMMARY_METRICS = [
    "return", "dirt_cleaned", "efficiency", "wasted_moves", "heavy_entries", "collisions",
    "coverage", "steps",
]


class ReportError(Exception):
    """An input table that cannot be used, said so that the user knows which and why."""


def episode_metrics(rows):
    """The metric columns of rows from read_eval_csv, in the CSV's order."""
    return [c for c in rows[0] if c not in ("agent", "episode", "seed")] if rows else []


def read_eval_csv(path, agent):
    """The rows of one `svc-agent eval --csv` file as dicts of floats (agent and seed kept):
    every column but agent and seed is a metric, and the summary's must be among them."""
    try:
        with open(path, newline="") as f:
            reader = csv.DictReader(f)
            columns = [c.strip() for c in (reader.fieldnames or [])]
            metrics = [c for c in columns if c not in ID_COLUMNS]
            missing = [m for m in SUMMARY_METRICS if m not in columns]
            if missing:
                raise ReportError(f"{path}: no column {', '.join(missing)} "
                                  f"(columns: {', '.join(columns) or 'none'})")
            rows = []
            for i, raw in enumerate(reader):
                raw = {(k or "").strip(): (v or "").strip() for k, v in raw.items()}
                row = {"agent": agent, "episode": i, "seed": raw.get("seed", "")}
                for m in metrics:
                    try:
                        row[m] = float(raw[m])
                    except ValueError:
                        raise ReportError(f"{path}: row {i + 1}: {m} is {raw[m]!r}, not a number")
                rows.append(row)
    except OSError as e:
        raise ReportError(f"cannot read {path}: {e.strerror}")
    if not rows:
        raise ReportError(f"{path}: no episodes")
    return rows


def _number(x):
    if isinstance(x, float) and x.is_integer() and abs(x) < 1e15:
        return str(int(x))
    return repr(x) if isinstance(x, float) else str(x)


def write_compare_csv(rows, path):
    """compare.csv: agent, episode, seed and every metric; all agents' files must have the
    same metrics (they come from the same svc-agent)."""
    columns = ["agent", "episode", "seed"] + episode_metrics(rows)
    for r in rows:
        if set(r) != set(columns):
            raise ReportError(f"the episodes of {r['agent']} have the columns "
                              f"{', '.join(sorted(r))}, those of {rows[0]['agent']} "
                              f"{', '.join(sorted(rows[0]))}")
    with open(path, "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(columns)
        for r in rows:
            w.writerow([_number(r[c]) for c in columns])


def summarize(rows, agents):
    """{agent: {metric: (mean, half width, n)}} for the agents in order."""
    out = {}
    for agent in agents:
        mine = [r for r in rows if r["agent"] == agent]
        out[agent] = {m: mean_ci95([r[m] for r in mine]) for m in SUMMARY_METRICS}
    return out


def _fmt(mean, half, metric):
    digits = 3 if metric in ("dirt_cleaned", "efficiency", "coverage") else 1
    if math.isnan(mean):
        return "n/a"
    if math.isnan(half):
        return f"{mean:.{digits}f}"
    return f"{mean:.{digits}f} ± {half:.{digits}f}"


def markdown_table(summary):
    """One row per agent; each cell the mean ± the half width of its 95 % interval."""
    lines = ["| agent | episodes | " + " | ".join(SUMMARY_METRICS) + " |",
             "|---|---:|" + "---:|" * len(SUMMARY_METRICS)]
    for agent, metrics in summary.items():
        n = metrics[SUMMARY_METRICS[0]][2]
        cells = [_fmt(*metrics[m][:2], m) for m in SUMMARY_METRICS]
        lines.append(f"| {agent} | {n} | " + " | ".join(cells) + " |")
    return "\n".join(lines) + "\n"


def write_markdown(summary, path, settings, notes=()):
    """compare.md: the table, then how it was made (every setting), then any notes."""
    parts = ["# Agents compared\n",
             "Mean ± half width of the 95 % confidence interval (Student's t) over the held-out "
             "episodes. `dirt_cleaned` is the share of the map's dirt cleaned, `efficiency` "
             "dirt cells cleaned per step (at most 1): the paper's measure of a good cleaner is "
             "both high.\n",
             markdown_table(summary),
             "\n## Settings\n"]
    parts += [f"- {k}: {v}" for k, v in settings.items()]
    if notes:
        parts.append("\n## Notes\n")
        parts += [f"- {n}" for n in notes]
    with open(path, "w") as f:
        f.write("\n".join(parts) + "\n")


def read_training_log(path):
    """(steps, {metric: values}) from a `svc-agent train --log` CSV, or None if it has no
    usable columns. The step column is the first named like steps; the curves are every
    other numeric column whose name mentions return, dirt or efficiency."""
    try:
        with open(path, newline="") as f:
            reader = csv.DictReader(f)
            columns = [(c or "").strip() for c in (reader.fieldnames or [])]
            rows = [{(k or "").strip(): v for k, v in r.items()} for r in reader]
    except OSError:
        return None
    step_col = next((c for c in columns if c.lower() in ("steps", "step", "env_steps",
                                                          "total_steps", "timesteps")), None)
    if step_col is None:
        step_col = next((c for c in columns if "step" in c.lower()), None)
    if step_col is None or not rows:
        return None
    wanted = [c for c in columns if c != step_col and any(
        k in c.lower() for k in ("return", "dirt_cleaned", "efficiency"))]
    steps, curves = [], {c: [] for c in wanted}
    for r in rows:
        try:
            s = float(r[step_col])
        except (TypeError, ValueError):
            continue
        values = {}
        for c in wanted:
            try:
                values[c] = float(r[c])
            except (TypeError, ValueError):
                values[c] = float("nan")
        steps.append(s)
        for c in wanted:
            curves[c].append(values[c])
    if not steps:
        return None
    return steps, curves
