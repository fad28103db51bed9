"""How long the comparison took, per stage and per training, in wall seconds: so that how
the run's budget is divided is read off the run itself; and where each program ran."""

import csv
import datetime
from dataclasses import dataclass, field


@dataclass
class Timings:
    """Wall seconds of what the run did, in order: stages, and the trainings within them."""
    entries: list = field(default_factory=list)  # (name, seconds, indented)

    def add(self, name, seconds, part=False):
        self.entries.append((name, seconds, part))

    def total(self):
        return sum(s for _, s, part in self.entries if not part)

    def lines(self):
        return [f"{'  ' if part else ''}{name}: {seconds:.1f} s"
                for name, seconds, part in self.entries] + [f"total: {self.total():.1f} s"]

    def markdown(self):
        rows = ["| what | wall seconds |", "|---|---:|"]
        rows += [f"| {'&nbsp;&nbsp;' if part else ''}{name} | {seconds:.1f} |"
                 for name, seconds, part in self.entries]
        rows.append(f"| **total** | **{self.total():.1f}** |")
        return "\n".join(rows) + "\n"


class TaskLog:
    """tasks.csv: one row per program run as it ends well (a training stage, an evaluation, a
    film): its name, the worker that ran it ("local" on this machine), when it started (UTC),
    its wall seconds there and in how many attempts (more than one: a worker died running
    it, and it ran again elsewhere). Written as the run goes, so a run that stops keeps the
    record of what it finished."""

    COLUMNS = ["task", "worker", "start", "seconds", "attempts"]

    def __init__(self, path):
        self.path = path
        with open(path, "w", newline="") as f:
            csv.writer(f).writerow(self.COLUMNS)

    def add(self, task):
        start = datetime.datetime.fromtimestamp(task.started_at, datetime.timezone.utc)
        with open(self.path, "a", newline="") as f:
            csv.writer(f).writerow([task.stage, task.worker,
                                    start.isoformat(timespec="milliseconds"),
                                    f"{task.seconds:.2f}", task.attempts])
