"""How a learner trains in the comparison: its budget (steps, copies, hyper-parameters, extra
environment settings) and, optionally, a curriculum of map sizes run one after the other."""

from dataclasses import dataclass, replace


@dataclass(frozen=True)
class Stage:
    """One training run of a curriculum: `steps` environment steps (all copies together) on
    height x width maps; every other environment setting is the task's. `params`: `--param
    name=value` for this stage's training only, given after the budget's (so a name in both
    takes the stage's value). A resumed run keeps its checkpoint's parameters, so a name set
    here holds in the later stages too unless the budget or a later stage sets it again."""
    height: int
    width: int
    steps: int
    params: tuple = ()

    def __post_init__(self):
        object.__setattr__(self, "params", tuple(self.params))

    def __str__(self):
        extra = f" ({' '.join(self.params)})" if self.params else ""
        return f"{self.height}x{self.width} {self.steps} steps{extra}"


@dataclass(frozen=True)
class Budget:
    """`steps` on the evaluation's maps, or `stages`: a curriculum, each stage continuing from
    the previous one's checkpoint. `params` are `--param name=value` for training (the
    checkpoint carries them to evaluation); `sets` are `--set name=value` for training,
    evaluation and films alike, since they change what the agent observes. `temperature`: the
    evaluation samples the policy at it (`svc-agent eval --temperature`; training always at
    1), and a row other than 1 is also evaluated at 1 in the same run."""
    steps: int = 0
    envs: int = 16
    params: tuple = ()
    sets: tuple = ()
    stages: tuple = ()
    temperature: float = 1.0

    def __post_init__(self):
        # Lists are the natural thing to write in the table; the budget stays immutable.
        for name in ("params", "sets", "stages"):
            object.__setattr__(self, name, tuple(getattr(self, name)))
        if bool(self.steps) == bool(self.stages):
            raise ValueError("a Budget has either steps or stages")
        if not self.temperature > 0:
            raise ValueError("a Budget's temperature must be above 0")

    @property
    def total_steps(self):
        return sum(s.steps for s in self.stages) if self.stages else self.steps


def parse_curriculum(text):
    """'16x16:1000000,32x32:2000000' as Stages; 'none' as no curriculum (an empty tuple).
    ValueError names the part that is wrong."""
    if text.strip().lower() == "none":
        return ()
    stages = []
    for part in text.split(","):
        try:
            size, steps = part.strip().split(":")
            height, width = size.lower().split("x")
            stage = Stage(int(height), int(width), int(steps))
        except ValueError:
            raise ValueError(f"'{part.strip()}' is not HEIGHTxWIDTH:STEPS")
        if min(stage.height, stage.width, stage.steps) < 1:
            raise ValueError(f"'{part.strip()}': sizes and steps must be at least 1")
        stages.append(stage)
    return tuple(stages)


def plan(budget, height, width, train_steps=None, envs=None, stages=None):
    """The trainings one learner runs, in order, as Stages, and its copies.

    height, width: the evaluation's maps (a budget without stages trains on them).
    train_steps replaces the learner's total steps; a curriculum keeps each stage's share of
    it (at least one step of every copy per stage, so that no stage is empty).
    envs replaces the budget's copies; stages (a tuple, possibly empty) its curriculum."""
    copies = envs or budget.envs
    chosen = budget.stages if stages is None else stages
    if not chosen:
        chosen = (Stage(height, width, budget.total_steps),)
    if train_steps:
        total = sum(s.steps for s in chosen)
        chosen = tuple(replace(s, steps=max(copies, round(train_steps * s.steps / total)))
                       for s in chosen)
    return list(chosen), copies
