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
# The full task's extra column: the share of episodes the agent ended by its own STOP.
STOP_METRIC = "stopped"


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


def ended_by_stop(row, max_steps, collision):
    """1.0 if the episode of this row ended by the agent's own STOP, else 0.0. SPEC ends an
    episode early only at a wall (collision terminate) or at STOP, and truncates it at
    max_steps; so it stopped if it ended before max_steps without a terminating wall. With
    bumps a wall never ends an episode: any early end is a STOP. (A STOP on the very step that
    reaches max_steps counts as a truncation: the episode's metrics cannot tell them apart.)"""
    early = row["steps"] < max_steps
    if collision == "terminate":
        return 1.0 if early and row["collisions"] == 0 else 0.0
    return 1.0 if early else 0.0


def with_stop_share(rows, max_steps, collision):
    """The rows, each with the STOP_METRIC column (0 or 1) beside SPEC's metrics."""
    return [dict(r, **{STOP_METRIC: ended_by_stop(r, max_steps, collision)}) for r in rows]


def summarize(rows, agents, metrics=SUMMARY_METRICS):
    """{agent: {metric: (mean, half width, n)}} for the agents in order. A 0/1 column's
    mean is a share, and its interval the same Student's t one as the other columns'."""
    out = {}
    for agent in agents:
        mine = [r for r in rows if r["agent"] == agent]
        out[agent] = {m: mean_ci95([r[m] for r in mine]) for m in metrics}
    return out


def _fmt(mean, half, metric):
    digits = 3 if metric in ("dirt_cleaned", "efficiency", "coverage", STOP_METRIC) else 1
    if math.isnan(mean):
        return "n/a"
    if math.isnan(half):
        return f"{mean:.{digits}f}"
    return f"{mean:.{digits}f} ± {half:.{digits}f}"


def summary_metrics(summary):
    """The metrics of a summary, in its order (SUMMARY_METRICS, then any extra column)."""
    return list(next(iter(summary.values()))) if summary else list(SUMMARY_METRICS)


def markdown_table(summary):
    """One row per agent; each cell the mean ± the half width of its 95 % interval."""
    columns = summary_metrics(summary)
    lines = ["| agent | episodes | " + " | ".join(columns) + " |",
             "|---|---:|" + "---:|" * len(columns)]
    for agent, metrics in summary.items():
        n = metrics[columns[0]][2]
        cells = [_fmt(*metrics[m][:2], m) for m in columns]
        lines.append(f"| {agent} | {n} | " + " | ".join(cells) + " |")
    return "\n".join(lines) + "\n"


def write_markdown(summary, path, settings, notes=(), timings=None):
    """compare.md: the table, then how it was made (every setting), how long each part took
    (timings: Markdown text), then any notes."""
    explain = ("Mean ± half width of the 95 % confidence interval (Student's t) over the "
               "held-out episodes. `dirt_cleaned` is the share of the map's dirt cleaned, "
               "`efficiency` dirt cells cleaned per step (at most 1): the paper's measure of a "
               "good cleaner is both high.")
    if STOP_METRIC in summary_metrics(summary):
        explain += (f" `{STOP_METRIC}` is the share of episodes the agent ended by its own "
                    "STOP (not at a wall, not truncated at max_steps).")
    parts = ["# Agents compared\n", explain + "\n", markdown_table(summary), "\n## Settings\n"]
    parts += [f"- {k}: {v}" for k, v in settings.items()]
    if timings:
        parts += ["\n## Time\n", timings]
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
