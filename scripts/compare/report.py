"""The comparison's tables: every episode of every agent and training run in one CSV, the
summary in Markdown (mean and 95 % interval of each of the episode metrics of docs/world.md, per
agent), and the statistics over training runs (IQM, stratified bootstrap intervals, probability of
improvement) of the headline metrics."""

import csv
import math

from . import aggregates
from .stats import mean_ci95

# The episode metrics (docs/world.md, Infos and metrics) are whatever columns `svc-agent eval --csv`
# writes after `agent` and `seed`: svc-agent takes them from svc.proto, so a new metric needs no
# change here.
ID_COLUMNS = ("agent", "seed")
# compare.csv's columns before the metrics: which agent, which of its training runs (the
# training seed; empty for an agent that does not train), which episode on which map.
COMPARE_ID_COLUMNS = ("agent", "train_seed", "episode", "seed")
# The paper's measure of a good cleaner: most of the dirt, with the fewest steps. These get
# the statistics over training runs and the performance profiles; compare.md says what each
# one is in these words.
HEADLINE_MEANINGS = {
    "dirt_cleaned": "the share of the map's dirt cleaned",
    "efficiency": "dirt cells cleaned per step (at most 1)",
}
HEADLINE_METRICS = tuple(HEADLINE_MEANINGS)
# The learning curves drawn under the bars: each one's title and the names its column may
# have in a `svc-agent train --log` CSV (exact names first, then any column containing one).
# read_training_log keeps these columns and plot_figure7 draws them: a curve is added here.
LEARNING_CURVES = (
    ("return", ("mean_return", "episode_return", "return")),
    ("dirt cleaned (share)", ("dirt_cleaned", "mean_dirt_cleaned")),
)
# The agent every learner's probability of improvement is measured against.
REFERENCE_AGENT = "greedy"
# The full task's extra column: the share of episodes the agent ended by its own STOP.
STOP_METRIC = "stopped"
# Of the columns needed to tell a STOP from a wall or a truncation.
STOP_INPUTS = ("steps", "collisions")


class ReportError(Exception):
    """An input table that cannot be used, said so that the user knows which and why."""


def episode_metrics(rows):
    """The metric columns of rows from read_eval_csv, in the CSV's order."""
    return [c for c in rows[0] if c not in COMPARE_ID_COLUMNS] if rows else []


def read_eval_csv(path, agent, train_seed=""):
    """The rows of one `svc-agent eval --csv` file as dicts of floats (agent, seed and the
    training seed of the run that was evaluated kept): every column but agent and seed is a
    metric, and the headline metrics must be among them."""
    try:
        with open(path, newline="") as f:
            reader = csv.DictReader(f)
            columns = [c.strip() for c in (reader.fieldnames or [])]
            metrics = [c for c in columns if c not in ID_COLUMNS]
            missing = [m for m in HEADLINE_METRICS if m not in columns]
            if missing:
                raise ReportError(f"{path}: no column {', '.join(missing)} "
                                  f"(columns: {', '.join(columns) or 'none'})")
            clash = [m for m in metrics if m in COMPARE_ID_COLUMNS]
            if clash:
                raise ReportError(f"{path}: a metric named {', '.join(clash)} would clash with "
                                  "compare.csv's own column")
            rows = []
            for i, raw in enumerate(reader):
                raw = {(k or "").strip(): (v or "").strip() for k, v in raw.items()}
                row = {"agent": agent, "train_seed": train_seed, "episode": i,
                       "seed": raw.get("seed", "")}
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
    """compare.csv: agent, train_seed, episode, seed and every metric; all agents' files must
    have the same metrics (they come from the same svc-agent)."""
    columns = list(COMPARE_ID_COLUMNS) + episode_metrics(rows)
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
    """1.0 if the episode of this row ended by the agent's own STOP, else 0.0. The world ends an
    episode early only at a wall (collision terminate) or at STOP, and truncates it at
    max_steps; so it stopped if it ended before max_steps without a terminating wall. With
    bumps a wall never ends an episode: any early end is a STOP. (A STOP on the very step that
    reaches max_steps counts as a truncation: the episode's metrics cannot tell them apart.)"""
    early = row["steps"] < max_steps
    if collision == "terminate":
        return 1.0 if early and row["collisions"] == 0 else 0.0
    return 1.0 if early else 0.0


def with_stop_share(rows, max_steps, collision):
    """The rows, each with the STOP_METRIC column (0 or 1) beside the world's metrics."""
    missing = [c for c in STOP_INPUTS if rows and c not in rows[0]]
    if missing:
        raise ReportError(f"the evaluations have no column {', '.join(missing)}: the share "
                          "of episodes ended by STOP cannot be told")
    return [dict(r, **{STOP_METRIC: ended_by_stop(r, max_steps, collision)}) for r in rows]


def summarize(rows, agents, metrics=None):
    """{agent: {metric: (mean, half width, n)}} for the agents in order, over all of an
    agent's episodes (every training run's); metrics: every metric column of the rows unless
    given. A 0/1 column's mean is a share, and its interval the same Student's t one as the
    other columns'. Each entry also keeps how many digits its values deserve."""
    metrics = episode_metrics(rows) if metrics is None else metrics
    out = {}
    for agent in agents:
        mine = [r for r in rows if r["agent"] == agent]
        out[agent] = {m: mean_ci95([r[m] for r in mine]) for m in metrics}
    digits = {m: _digits(m, [r[m] for r in rows]) for m in metrics}
    return Summary(out, digits)


class Summary(dict):
    """summarize()'s {agent: {metric: (mean, half, n)}}, with the digits each metric is shown
    with (its `digits`)."""

    def __init__(self, entries, digits):
        super().__init__(entries)
        self.digits = digits


def _digits(metric, values):
    """Three decimals for shares and rates (a column whose values all lie in [0, 1] and are
    not all whole, or the STOP share), one for counts and returns."""
    finite = [v for v in values if not math.isnan(v)]
    share = finite and all(0 <= v <= 1 for v in finite) and (
        metric == STOP_METRIC or any(not float(v).is_integer() for v in finite))
    return 3 if share else 1


def _fmt(mean, half, digits):
    if math.isnan(mean):
        return "n/a"
    if math.isnan(half):
        return f"{mean:.{digits}f}"
    return f"{mean:.{digits}f} ± {half:.{digits}f}"


def summary_metrics(summary):
    """The metrics of a summary, in its order (the eval CSV's, then any extra column)."""
    return list(next(iter(summary.values()))) if summary else []


def markdown_table(summary):
    """One row per agent; each cell the mean ± the half width of its 95 % interval."""
    columns = summary_metrics(summary)
    digits = getattr(summary, "digits", {})
    lines = ["| agent | episodes | " + " | ".join(columns) + " |",
             "|---|---:|" + "---:|" * len(columns)]
    for agent, metrics in summary.items():
        n = metrics[columns[0]][2]
        cells = [_fmt(*metrics[m][:2], digits.get(m, 3)) for m in columns]
        lines.append(f"| {agent} | {n} | " + " | ".join(cells) + " |")
    return "\n".join(lines) + "\n"


def score_matrix(rows, agent, metric):
    """(train seeds, maps' seeds, matrix (runs, maps)) of one agent's metric: a row per
    training run in the order of its seeds, a column per map in the order of the episodes.
    Every run must have played the same maps."""
    mine = [r for r in rows if r["agent"] == agent]
    seeds = sorted({r["train_seed"] for r in mine}, key=lambda s: (s == "", str(s).zfill(20)))
    runs = []
    maps = None
    for s in seeds:
        run = sorted((r for r in mine if r["train_seed"] == s), key=lambda r: r["episode"])
        these = [r["seed"] for r in run]
        if maps is None:
            maps = these
        elif these != maps:
            raise ReportError(f"{agent}: the run of training seed {s} played other maps than "
                              f"the run of seed {seeds[0]}")
        runs.append([r[metric] for r in run])
    return seeds, maps or [], runs


def robust_summary(rows, agents, metrics=HEADLINE_METRICS, reference=REFERENCE_AGENT):
    """The statistics over training runs, per agent and headline metric: {"agents": {agent:
    {"runs": [train seeds], metric: {"mean": (point, low, high), "iqm": (...), "run_means":
    [(seed, mean)]}}}, "improvement": {learner: {metric: (point, low, high)}}} with 95 %
    stratified bootstrap intervals; "improvement" is P(learner > reference) for every agent
    with training runs, when the reference agent is among the agents."""
    out = {"agents": {}, "improvement": {}, "reference": None, "metrics": list(metrics)}
    matrices = {}
    for agent in agents:
        entry = {}
        for metric in metrics:
            seeds, maps, m = score_matrix(rows, agent, metric)
            matrices[agent, metric] = (maps, m)
            entry["runs"] = seeds
            entry[metric] = {
                "mean": aggregates.interval(aggregates.mean, m),
                "iqm": aggregates.interval(aggregates.iqm, m),
                "run_means": list(zip(seeds, aggregates.run_means(m))),
            }
        out["agents"][agent] = entry
    if reference in agents:
        out["reference"] = reference
        for agent in agents:
            if agent == reference or out["agents"][agent]["runs"] == [""]:
                continue  # a baseline: no training runs to speak of
            out["improvement"][agent] = {}
            for metric in metrics:
                maps, x = matrices[agent, metric]
                ref_maps, y = matrices[reference, metric]
                if maps != ref_maps:
                    raise ReportError(f"{agent} and {reference} played different maps")
                out["improvement"][agent][metric] = aggregates.interval(
                    aggregates.probability_of_improvement, x, y)
    return out


def _ci(point, low, high, digits, one_run):
    if one_run:
        return f"{point:.{digits}f}"
    return f"{point:.{digits}f} [{low:.{digits}f}, {high:.{digits}f}]"


def _spread(run_means, digits):
    if len(run_means) < 2:
        return "–"
    (worst_seed, worst), (best_seed, best) = (min(run_means, key=lambda x: x[1]),
                                              max(run_means, key=lambda x: x[1]))
    return (f"{worst:.{digits}f} (seed {worst_seed}) – {best:.{digits}f} (seed {best_seed})")


def robust_markdown(robust, digits=3):
    """Two tables: per agent, the mean and IQM of each headline metric with their intervals
    and the worst and best training run's mean; then each learner's probability of
    improvement over the reference agent."""
    metrics = robust["metrics"]
    head = ["agent", "runs"]
    for m in metrics:
        head += [f"{m} mean", f"{m} IQM", f"{m}: worst – best run"]
    lines = ["| " + " | ".join(head) + " |", "|---|---:|" + "---:|" * (len(head) - 2)]
    for agent, entry in robust["agents"].items():
        one = len(entry["runs"]) < 2
        cells = [agent, str(len(entry["runs"]))]
        for m in metrics:
            e = entry[m]
            cells += [_ci(*e["mean"], digits, one), _ci(*e["iqm"], digits, one),
                      _spread(e["run_means"], digits)]
        lines.append("| " + " | ".join(cells) + " |")
    text = "\n".join(lines) + "\n"
    if robust["improvement"]:
        ref = robust["reference"]
        lines = ["| learner | runs | " + " | ".join(f"P({m} > {ref})" for m in metrics) + " |",
                 "|---|---:|" + "---:|" * len(metrics)]
        for agent, entry in robust["improvement"].items():
            runs = len(robust["agents"][agent]["runs"])
            lines.append(f"| {agent} | {runs} | " + " | ".join(
                _ci(*entry[m], 2, runs < 2) for m in metrics) + " |")
        text += "\n" + "\n".join(lines) + "\n"
    return text


ROBUST_EXPLAINED = (
    "Over all (training run × held-out map) scores of each agent: the mean and the "
    "interquartile mean (IQM: the mean of the middle half of the scores, robust to a few "
    "outlying runs or maps), each with its 95 % stratified bootstrap interval "
    f"({aggregates.BOOTSTRAP_RESAMPLES} resamples, seed {aggregates.BOOTSTRAP_SEED}: each "
    "map's training runs drawn with replacement, maps never mixed), so the interval says how "
    "much another set of training seeds could move the figure on these maps; and the worst "
    "and best training run's mean. An agent with one run (a baseline, or `--seeds 1`) has "
    "nothing to resample: its figures stand without an interval, and the table of every "
    f"metric below gives the spread over maps. `P(m > {REFERENCE_AGENT})` is the probability "
    f"of improvement: the chance that a run of the learner scores higher than "
    f"{REFERENCE_AGENT} on a map "
    "drawn from the held-out ones (ties count one half; 0.5 is a draw), with its interval.")


def write_markdown(summary, path, settings, notes=(), timings=None, robust=None,
                   profiles=()):
    """compare.md: the statistics over training runs (robust: robust_summary's), the table of
    every metric, then how it was made (every setting), how long each part took (timings:
    Markdown text), then any notes; profiles: the performance-profile images to link."""
    explain = ("Mean ± half width of the 95 % confidence interval (Student's t) over every "
               "held-out episode of every training run. "
               + ", ".join(f"`{m}` is {meaning}" for m, meaning in HEADLINE_MEANINGS.items())
               + ": a good cleaner, by the paper's measure, scores high on each.")
    if STOP_METRIC in summary_metrics(summary):
        explain += (f" `{STOP_METRIC}` is the share of episodes the agent ended by its own "
                    "STOP (not at a wall, not truncated at max_steps).")
    parts = ["# Agents compared\n"]
    if robust:
        parts += ["## Over training runs\n", ROBUST_EXPLAINED + "\n", robust_markdown(robust)]
        if profiles:
            parts.append("Performance profiles (the share of runs' scores above each "
                         "threshold, with 95 % bands): " + ", ".join(
                             f"[{name}]({name})" for name in profiles) + ".\n")
    parts += ["## Every metric\n", explain + "\n", markdown_table(summary), "\n## Settings\n"]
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
    other numeric column whose name contains one of LEARNING_CURVES' names."""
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
    keys = [key for _, curve_keys in LEARNING_CURVES for key in curve_keys]
    wanted = [c for c in columns if c != step_col and any(k in c.lower() for k in keys)]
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
