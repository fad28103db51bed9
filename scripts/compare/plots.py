"""The paper's Figure 7, redrawn: per-agent bars of every summary metric with their 95 %
intervals, and below them the learning curves of the trained agents."""

import math

import matplotlib

matplotlib.use("Agg")  # files only: the script runs on machines without a display
import matplotlib.pyplot as plt  # noqa: E402

from .report import STOP_METRIC, summary_metrics  # noqa: E402

# One colour per agent, the same in every panel; learning agents in the paper's order.
AGENT_COLOURS = {
    "random": "#9e9e9e", "greedy": "#333333", "reinforce": "#1f77b4", "svc-a2c": "#d62728",
    "a2c": "#2ca02c", "compass": "#9467bd", "ppo": "#ff7f0e",
}
_TITLES = {
    "return": "return", "dirt_cleaned": "dirt cleaned (share)", "efficiency":
    "efficiency (cleaned / step)", "wasted_moves": "wasted moves", "heavy_entries":
    "heavy-dirt entries", "collisions": "collisions", "coverage": "coverage", "steps": "steps",
    STOP_METRIC: "ended by its own STOP (share)",
}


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
    training_logs: {agent: (steps, curves)} as read_training_log returns (None entries are
    left out); stage_ends: {agent: [steps]} where a curriculum's stages ended, drawn on the
    learning curves."""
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
        ax.set_title(_TITLES.get(metric, metric))
        ax.axhline(0, color="black", linewidth=0.6)
        if all(math.isnan(m) or m >= 0 for m in means):
            ax.set_ylim(bottom=0)  # counts and shares: no empty negative half
        ax.grid(axis="y", alpha=0.3)

    logs = {a: log for a, log in training_logs.items() if log}
    panels = [("return", ("mean_return", "episode_return", "return")),
              ("dirt cleaned (share)", ("dirt_cleaned", "mean_dirt_cleaned"))]
    for j, (label, keys) in enumerate(panels):
        ax = fig.add_subplot(grid[bar_rows, 2 * j:2 * j + 2])
        drawn = 0
        for i, (agent, (steps, curves)) in enumerate(logs.items()):
            col = _curve_column(curves, *keys)
            if col is None:
                continue
            window = max(1, len(steps) // 50)
            colour = _colour(agent, i + 2)
            ax.plot(steps, _smooth(curves[col], window), label=agent, color=colour)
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
