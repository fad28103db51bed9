"""Whether a run reproduced a reference run (by default the committed docs/results/): its
compare.csv identical, or differing in how many rows. Runs are compared only when they had
the same settings, which every run records in compare.settings.json beside its compare.csv,
so that the check never guesses what the reference was made with."""

import csv
import json
import os

SETTINGS_FILE = "compare.settings.json"
CSV_FILE = "compare.csv"
# The rows of compare.csv are told apart by these columns.
ROW_KEY = ("agent", "train_seed", "episode")


def write_settings(out, settings, command):
    """compare.settings.json in `out`: `settings` (what decides compare.csv's figures, as
    compare_agents lists them) and, for people, the command that made it."""
    with open(os.path.join(out, SETTINGS_FILE), "w") as f:
        json.dump({"settings": settings, "command": command}, f, indent=1, sort_keys=True)
        f.write("\n")


def _read_csv(path):
    with open(path, newline="") as f:
        reader = csv.reader(f)
        header = next(reader, [])
        return header, [row for row in reader]


def load(directory):
    """The reference in `directory`: {"dir", "csv": (header, rows) or None, "settings": dict
    or None, "problem": why it cannot be compared with, or None}. Read at the start of a run,
    since the run may write over it."""
    ref = {"dir": directory, "csv": None, "settings": None, "problem": None}
    csv_path = os.path.join(directory, CSV_FILE)
    settings_path = os.path.join(directory, SETTINGS_FILE)
    if not os.path.isfile(csv_path):
        ref["problem"] = f"there is no {csv_path} to compare with"
        return ref
    try:
        ref["csv"] = _read_csv(csv_path)
    except (OSError, csv.Error, UnicodeDecodeError) as e:
        ref["problem"] = f"{csv_path} cannot be read ({e})"
        return ref
    try:
        with open(settings_path) as f:
            ref["settings"] = json.load(f)["settings"]
    except FileNotFoundError:
        ref["problem"] = (f"{csv_path} has no {SETTINGS_FILE} beside it to say which settings "
                          "made it")
    except (OSError, ValueError, KeyError, TypeError) as e:
        ref["problem"] = f"{settings_path} cannot be read ({e})"
    return ref


def setting_differences(mine, theirs):
    """['name: this run's value, the reference's value', ...] for every setting that differs
    (a training plan: the runs that differ), in the order of the settings."""
    out = []
    for key in list(mine) + [k for k in theirs if k not in mine]:
        a, b = mine.get(key, "(none)"), theirs.get(key, "(none)")
        if a == b:
            continue
        if key == "trainings" and isinstance(a, dict) and isinstance(b, dict):
            runs = [r for r in list(a) + [r for r in b if r not in a] if a.get(r) != b.get(r)]
            out.append(f"the training plans of {', '.join(runs)} differ")
        else:
            out.append(f"{key} {json.dumps(a)} here, {json.dumps(b)} there")
    return out


def row_differences(mine, theirs):
    """(rows that differ, rows compared): a row differs when a value in it differs or the
    other table has no row of its key; different columns make every row differ."""
    (h1, r1), (h2, r2) = mine, theirs
    if h1 != h2:
        return max(len(r1), len(r2)), max(len(r1), len(r2))
    key = [h1.index(k) for k in ROW_KEY if k in h1]

    def keyed(rows):
        return {tuple(r[i] for i in key): r for r in rows}

    a, b = keyed(r1), keyed(r2)
    keys = set(a) | set(b)
    return sum(1 for k in keys if a.get(k) != b.get(k)), len(keys)


def verdict(csv_path, settings, reference):
    """The sentence a run ends with: identical to the reference, differing in N rows, or not
    comparable and why."""
    where = os.path.join(reference["dir"], CSV_FILE)
    if reference["problem"]:
        return f"reproduction: not checked: {reference['problem']}"
    differences = setting_differences(json.loads(json.dumps(settings)), reference["settings"])
    if differences:
        return (f"reproduction: not comparable with {where}: it was made with other settings ("
                + "; ".join(differences) + ")")
    diff, total = row_differences(_read_csv(csv_path), reference["csv"])
    if diff == 0:
        return f"reproduction: compare.csv is identical to {where} ({total} rows)"
    return (f"reproduction: compare.csv differs from {where} in {diff} row"
            f"{'s' if diff != 1 else ''} of {total}")
