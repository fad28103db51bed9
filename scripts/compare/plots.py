"""The paper's Figure 7, redrawn: per-agent bars of every summary metric with their 95 %
intervals, and below them the learning curves of the trained agents; and the performance
profiles of the headline metrics over training runs."""

import math

import matplotlib
import numpy as np

matplotlib.use("Agg")  # files only: the script runs on machines without a display
import matplotlib.pyplot as plt  # noqa: E402

from . import aggregates  # noqa: E402
from .report import LEARNING_CURVES, STOP_METRIC, score_matrix, summary_metrics  # noqa: E402

# One colour per agent, the same in every panel; learning agents in the paper's order.
AGENT_COLOURS = {
    "random": "#9e9e9e", "greedy": "#333333", "reinforce": "#1f77b4", "svc-a2c": "#d62728",
    "a2c": "#2ca02c", "compass": "#9467bd", "ppo": "#ff7f0e",
}


def _title(metric):
    """A metric's panel title: its name as svc-agent writes it, in words."""
    if metric == STOP_METRIC:
        return "ended by its own STOP (share)"
    return metric.replace("_", " ")


def _colour(agent, i):
    return AGENT_COLOURS.get(agent, f"C{i % 10}")


def _smooth(values, window):
    """Trailing mean over `window` points, ignoring NaNs, so noisy logs read as curves."""
    out = []
    for i in range(len(values)):
        xs = [v for v in values[max(0, i - window + 1):i + 1] if not math.isnan(v)]
        out.append(sum(xs) / len(xs) if xs else float("nan"))
    return out


def _curve_column(curves, *keys):
    for key in keys:
        for c in curves:
            if c.lower() == key:
                return c
    for key in keys:
        for c in curves:
            if key in c.lower():
                return c
    return None


def plot_figure7(summary, training_logs, path, title="", stage_ends=None):
    """summary: {agent: {metric: (mean, half, n)}}, one bar panel per metric;
    training_logs: {agent: [log, ...]}, one log per training run, each as read_training_log
    returns it (None entries are left out), a learner's runs drawn in its colour;
    stage_ends: {agent: [steps]} where a curriculum's stages ended, drawn on the learning
    curves."""
    agents = list(summary)
    metrics = summary_metrics(summary)
    bar_rows = (len(metrics) + 3) // 4
    fig = plt.figure(figsize=(16, 11 + 3.5 * (bar_rows - 2)), constrained_layout=True)
    grid = fig.add_gridspec(bar_rows + 1, 4)
    for k, metric in enumerate(metrics):
        ax = fig.add_subplot(grid[k // 4, k % 4])
        means = [summary[a][metric][0] for a in agents]
        halves = [0.0 if math.isnan(summary[a][metric][1]) else summary[a][metric][1]
                  for a in agents]
        ax.bar(range(len(agents)), [0.0 if math.isnan(m) else m for m in means],
               yerr=halves, capsize=4, color=[_colour(a, i) for i, a in enumerate(agents)])
        ax.set_xticks(range(len(agents)), agents, rotation=20)
        ax.set_title(_title(metric))
        ax.axhline(0, color="black", linewidth=0.6)
        if all(math.isnan(m) or m >= 0 for m in means):
            ax.set_ylim(bottom=0)  # counts and shares: no empty negative half
        ax.grid(axis="y", alpha=0.3)

    logs = {a: [log for log in runs if log] for a, runs in training_logs.items()}
    width = 4 // len(LEARNING_CURVES)
    for j, (label, keys) in enumerate(LEARNING_CURVES):
        ax = fig.add_subplot(grid[bar_rows, width * j:width * j + width])
        drawn = 0
        for i, (agent, runs) in enumerate(logs.items()):
            colour = _colour(agent, i + 2)
            shown = 0
            for steps, curves in runs:
                col = _curve_column(curves, *keys)
                if col is None:
                    continue
                window = max(1, len(steps) // 50)
                ax.plot(steps, _smooth(curves[col], window), color=colour,
                        label=agent + (f" ({len(runs)} runs)" if len(runs) > 1 else "")
                        if not shown else None, alpha=1.0 if len(runs) == 1 else 0.6)
                shown += 1
            if shown:
                for end in (stage_ends or {}).get(agent, [])[:-1]:
                    ax.axvline(end, color=colour, linestyle=":", linewidth=1)
                drawn += 1
        ax.set_title(f"learning curve: {label}")
        ax.set_xlabel("training steps" + (" (dotted: a curriculum's stage ends)"
                                          if stage_ends else ""))
        ax.grid(alpha=0.3)
        if drawn:
            ax.legend()
        else:
            ax.text(0.5, 0.5, "no training log", ha="center", va="center",
                    transform=ax.transAxes)
    if title:
        fig.suptitle(title)
    fig.savefig(path, dpi=80)
    plt.close(fig)


def plot_profile(rows, agents, metric, path, title=""):
    """The performance profile of one metric: per agent, the share of its (training run,
    map) scores above each threshold tau, with the 95 % stratified bootstrap band (resampling
    each map's runs; an agent with one run has a line without a band)."""
    matrices = {a: score_matrix(rows, a, metric)[2] for a in agents}
    low = min(float(np.min(m)) for m in matrices.values())
    high = max(float(np.max(m)) for m in matrices.values())
    taus = np.linspace(low, high, 201) if high > low else np.array([low - 0.5, low, low + 0.5])
    fig, ax = plt.subplots(figsize=(8, 5), constrained_layout=True)
    for i, agent in enumerate(agents):
        m = matrices[agent]
        point, lo, hi = aggregates.interval(lambda x: aggregates.performance_profile(x, taus),
                                            m)
        colour = _colour(agent, i)
        runs = len(m)
        ax.plot(taus, point, color=colour, label=f"{agent} ({runs} run{'s' if runs > 1 else ''})")
        if runs > 1:
            ax.fill_between(taus, lo, hi, color=colour, alpha=0.2, linewidth=0)
    ax.set_xlabel(f"{_title(metric)}: threshold τ")
    ax.set_ylabel(f"share of runs' maps with {metric} > τ")
    ax.set_ylim(-0.02, 1.02)
    ax.grid(alpha=0.3)
    ax.legend()
    ax.set_title(title or f"performance profile: {_title(metric)}")
    fig.savefig(path, dpi=80)
    plt.close(fig)
