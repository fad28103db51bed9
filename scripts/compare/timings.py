"""How long the comparison took, per stage and per training, in wall seconds: so that how
the run's budget is divided is read off the run itself."""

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
