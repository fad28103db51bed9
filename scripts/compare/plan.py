"""What the comparison runs: each training run and each evaluation as the svc-agent command
lines it takes, from compare_agents' parsed command line. The LEARNERS rows of its task come
in args.budgets, what a baseline observes beyond the grey window in args.baseline_sets."""

import os
import subprocess

from .budgets import plan
from .runner import Task, program_help


def env_flags(height, width, max_steps, generator, collision):
    return ["--height", str(height), "--width", str(width), "--max-steps", str(max_steps),
            "--generator", generator, "--collision", collision]


def flag_list(flag, values):
    return [x for v in values for x in (flag, v)]


def connect_flags(endpoints):
    return flag_list("--connect", endpoints)


class Training:
    """One training run of a learner: the stages of its plan, one svc-agent run each, the
    later ones resuming the checkpoint of the one before (steps, learning curve and optimiser
    go on), the last one writing models/<run>.ckpt. `run` names its files: the learner's
    name, with its training seed when the learner trains more than once."""

    def __init__(self, name, budget, args, agent, endpoints, out, train_seed):
        self.name, self.budget, self.train_seed = name, budget, train_seed
        several = len(args.train_seeds) > 1
        self.run = f"{name}.seed{train_seed}" if several else name
        self.label = f"{name} seed {train_seed}" if several else name
        self.stages, self.envs = plan(budget, args.height, args.width, args.train_steps,
                                      args.envs, args.stages)
        self.model = os.path.join(out, "models", f"{self.run}.ckpt")
        self.log = os.path.join(out, f"train_{self.run}.csv")
        self.tasks = []
        done = 0  # steps the run will have made before each stage: --steps is the run's total
        previous = None
        for k, s in enumerate(self.stages):
            last = k == len(self.stages) - 1
            save = self.model if last else os.path.join(out, "models",
                                                         f"{self.run}.stage{k + 1}.ckpt")
            start = ["--resume", previous] if previous else []
            done += s.steps
            label = f"train {self.label}" + (f" stage {k + 1}/{len(self.stages)}"
                                             if len(self.stages) > 1 else "")
            self.tasks.append(Task(
                label,
                [agent, "train", "--algo", name, *start, *connect_flags(endpoints),
                 "--steps", str(done), "--envs", str(self.envs), "--seed", str(train_seed),
                 "--save", save, "--log", self.log,
                 *env_flags(s.height, s.width, args.max_steps, args.generator, args.collision),
                 *flag_list("--set", budget.sets), *flag_list("--param", budget.params),
                 *flag_list("--param", s.params)],
                os.path.join(out, "logs", f"{label.replace(' ', '_').replace('/', 'of')}.log"),
                name, args.stage_timeout,
                inputs=[previous, self.log] if previous else [], outputs=[save, self.log]))
            self.tasks[-1].what = str(s)
            self.tasks[-1].checkpoint = save
            previous = save

    def describe(self, seeds):
        """The plan in words; seeds: the training seeds of all of the learner's runs."""
        ranges = ", ".join(f"{s}..{s + self.envs - 1}" for s in seeds)
        text = (f"{self.envs} copies, seeds {ranges}" if len(seeds) == 1 else
                f"{len(seeds)} runs (training seeds {', '.join(map(str, seeds))}) of "
                f"{self.envs} copies each, seeds {ranges}")
        text += f", {sum(s.steps for s in self.stages)} steps"
        if len(self.stages) > 1:
            text += " in a curriculum: " + " → ".join(str(s) for s in self.stages)
        else:
            text += f" on {self.stages[0].height}x{self.stages[0].width} maps"
        if self.budget.params:
            text += "; --param " + " ".join(self.budget.params)
        if self.budget.sets:
            text += "; --set " + " ".join(self.budget.sets)
        if self.budget.temperature != 1:
            text += f"; evaluated at temperature {self.budget.temperature:g}"
        return text


def first_runs(trainings):
    """{learner: its first training run}: the one filmed."""
    out = {}
    for t in trainings:
        out.setdefault(t.name, t)
    return out


def result_settings(args, trainings):
    """What decides compare.csv's every figure (and nothing that does not, such as how many
    programs run at once or where): the record a reproduction is checked against."""
    return {
        "task": args.task, "no_compass": args.no_compass, "agents": args.agents,
        "seed": args.seed, "seeds": args.seeds,
        "episodes": args.episodes, "height": args.height, "width": args.width,
        "max_steps": args.max_steps, "generator": args.generator, "collision": args.collision,
        "deterministic": args.deterministic, "eval_envs": args.eval_envs,
        "trainings": {t.run: {"algo": t.name, "train_seed": t.train_seed, "envs": t.envs,
                              "stages": [[s.height, s.width, s.steps, *([list(s.params)]
                                                                         if s.params else [])]
                                         for s in t.stages],
                              "params": list(t.budget.params), "sets": list(t.budget.sets),
                              **({"temperature": t.budget.temperature}
                                 if t.budget.temperature != 1 else {})}
                      for t in trainings},
        **({"untrained": True} if args.untrained else {}),
    }


def untrained_name(learner):
    """The row of a learner evaluated untrained (--untrained)."""
    return f"{learner} untrained"


def at_one_name(learner):
    """The row of a learner whose LEARNERS row samples at another temperature, evaluated at
    temperature 1 (its policy as trained) in the same run."""
    return f"{learner} at T 1"


def action_flags(args, temperature):
    """How a learner's evaluation picks its actions: --deterministic, else a sample at
    `temperature` (1, the policy as trained, needs no flag)."""
    if args.deterministic:
        return ["--deterministic"]
    return [] if temperature == 1 else ["--temperature", f"{temperature:g}"]


def learner_flags(args, training, agent=None, temperature=None):
    """What a learner's evaluation and film need beyond a baseline's: its checkpoint, what it
    observes, and the action choice (at its row's temperature unless `temperature` says
    otherwise); a baseline observes what args.baseline_sets gives it, if anything."""
    if training is None:
        return flag_list("--set", args.baseline_sets.get(agent, []))
    t = training.budget.temperature if temperature is None else temperature
    return (["--load", training.model, *flag_list("--set", training.budget.sets)]
            + action_flags(args, t))


def sampled_at(args, learners):
    """{learner: its evaluation temperature} for the learners sampled at a temperature
    other than 1 (none with --deterministic)."""
    if args.deterministic:
        return {}
    return {a: args.budgets[a].temperature for a in learners
            if args.budgets[a].temperature != 1}


class Evaluation:
    """One `svc-agent eval` on the held-out maps: its row in compare.csv (`row`, `train_seed`),
    the agent it plays (`algo`), the training run it loads (None: a baseline, or a learner
    untrained) and the files it writes (`run`: eval/<run>.csv, logs/eval_<run>.log)."""

    def __init__(self, row, algo, out, training=None, untrained=False, temperature=None):
        self.row, self.algo, self.training, self.untrained = row, algo, training, untrained
        self.temperature = temperature  # None: the LEARNERS row's
        self.run = training.run if training else (f"{algo}.untrained" if untrained else algo)
        if temperature is not None:
            self.run += f".T{temperature:g}"
        self.label = ((training.label if training else row)
                      + (f" at T {temperature:g}" if temperature is not None else ""))
        self.train_seed = training.train_seed if training else ""
        self.csv = os.path.join(out, "eval", f"{self.run}.csv")


def evaluations(args, trainings, out):
    """Every evaluation in the report's order: each baseline, each learner's training runs
    (and, for a learner sampled at another temperature, its runs at temperature 1), then
    with --untrained each learner untrained."""
    others = sampled_at(args, [a for a in args.agents if a in args.budgets])
    evals = []
    for a in args.agents:
        runs = [t for t in trainings if t.name == a]
        evals += [Evaluation(a, a, out, t) for t in runs or [None]]
        if a in others:
            evals += [Evaluation(at_one_name(a), a, out, t, temperature=1) for t in runs]
    if args.untrained:
        evals += [Evaluation(untrained_name(a), a, out, untrained=True)
                  for a in args.agents if a in args.budgets]
    return evals


def shown_agents(args, trainings):
    """The agents of the report in order: evaluations()'s rows, each once (a learner's row
    comes once for all its training runs)."""
    return list(dict.fromkeys(e.row for e in evaluations(args, trainings, "")))


def eval_flags(args, e):
    """What an evaluation needs beyond a baseline's. A learner untrained has no checkpoint:
    the parameters that shape its actions (with_stop, compass_prior...) come from the
    command line, and its first weights from --seed."""
    if not e.untrained:
        return learner_flags(args, e.training, e.algo, e.temperature)
    budget = args.budgets[e.algo]
    return [*flag_list("--set", budget.sets), *flag_list("--param", budget.params),
            *action_flags(args, budget.temperature)]


def eval_tasks(args, agent, endpoints, trainings, out):
    """One `svc-agent eval` per evaluation, all on the same held-out maps."""
    copies = ["--envs", str(min(args.eval_envs, args.episodes))] \
        if "--envs" in program_help_of(agent, "eval") else []
    env = env_flags(args.height, args.width, args.max_steps, args.generator, args.collision)
    return [Task(f"eval {e.label}",
                 [agent, "eval", "--algo", e.algo, *eval_flags(args, e),
                  *connect_flags(endpoints), "--episodes", str(args.episodes),
                  "--seed", str(args.eval_seed), "--csv", e.csv, *copies, *env],
                 os.path.join(out, "logs", f"eval_{e.run}.log"), e.row,
                 args.stage_timeout, inputs=[e.training.model] if e.training else [],
                 outputs=[e.csv])
            for e in evaluations(args, trainings, out)]


def film_tasks(args, agent, endpoints, trainings, logs, out):
    """One `svc-agent eval --record` per agent (a learner's first training run), writing
    episode_<agent>.gif: one episode with the task's rules (so a film can show the STOP) and
    at most --film-steps steps. A learner on the memory observation films its explored map
    too."""
    size = (args.film_size, args.film_size) if args.film_size else (args.height, args.width)
    by_name = first_runs(trainings)
    tasks = []
    for a in args.agents:
        t = by_name.get(a)
        gif, csv_path = os.path.join(out, f"episode_{a}.gif"), os.path.join(logs, f"film_{a}.csv")
        tasks.append(Task(f"episodes {a}",
                          [agent, "eval", "--algo", a, *learner_flags(args, t, a),
                           *connect_flags(endpoints), "--episodes", "1", "--seed",
                           str(args.eval_seed), "--csv", csv_path,
                           "--record", gif, "--record-frames", str(args.film_steps + 1),
                           *env_flags(size[0], size[1], args.max_steps, args.generator,
                                      args.collision)],
                          os.path.join(logs, f"film_{a}.log"), a, args.stage_timeout,
                          inputs=[t.model] if t else [], outputs=[gif, csv_path]))
    return tasks


def program_help_of(program, command):
    try:
        out = subprocess.run([program, command, "--help"], capture_output=True, text=True,
                             timeout=20)
        return out.stdout + out.stderr
    except (OSError, subprocess.SubprocessError):
        return program_help(program)
