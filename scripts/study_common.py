"""What the study scripts and the sweep share: the common flags, a checked swarm run, CSV rows,
t intervals and Markdown tables."""
import argparse
import csv
import json
import statistics
import subprocess
import sys
from pathlib import Path

from scipy import stats

import verify_run  # the independent rule check, next to this script


def parser(doc, shape="hand", seeds=3, out="out/study"):
    """An ArgumentParser with --binary, --shape, --seeds (seeds 1..SEEDS) and --out."""
    p = argparse.ArgumentParser(description=doc,
                                formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--binary", default="build/bin/swarmbuild")
    p.add_argument("--shape", default=shape)
    p.add_argument("--seeds", type=int, default=seeds, help="seeds 1..SEEDS")
    p.add_argument("--out", default=out)
    return p


def swarm_grid(a):
    """What a swarm study's flags ask for: the --out folder (made if missing), the robot counts
    of --robots and the controllers of --controllers (comma lists), and the seeds 1..--seeds."""
    out = Path(a.out)
    out.mkdir(parents=True, exist_ok=True)
    robots = [int(x) for x in a.robots.split(",")]
    return out, robots, a.controllers.split(","), range(1, a.seeds + 1)


def swarm_run(binary, run_dir, flags):
    """Runs `swarmbuild swarm FLAGS --out RUN_DIR --force --quiet` and checks the run
    independently (scripts/verify_run.py). Returns its summary.json and the problems found;
    exits the study, naming the command, when swarmbuild fails (a dead state, exit 3, is a
    result, not a failure)."""
    cmd = [binary, "swarm"] + flags + ["--out", str(run_dir), "--force", "--quiet"]
    proc = subprocess.run(cmd, capture_output=True, text=True)
    if proc.returncode not in (0, 3):
        sys.exit(f"failed ({proc.returncode}): {' '.join(cmd)}\n{proc.stderr}")
    summary = json.loads((Path(run_dir) / "summary.json").read_text())
    problems, _, _, _ = verify_run.verify(Path(run_dir))
    return summary, problems


def write_rows(path, rows):
    """Writes `rows` (dicts with the same keys, in the same order) to the CSV file `path`, with
    a header of those keys."""
    with open(path, "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=list(rows[0].keys()))
        w.writeheader()
        w.writerows(rows)


def read_rows(path, text=(), floats=(), flags=()):
    """The rows that write_rows wrote to `path`, typed again: the columns named in `text` stay
    strings, those in `floats` are floats, those in `flags` booleans ("True"), every other
    column an integer; an empty cell is None."""
    def typed(key, value):
        if value == "":
            return None
        if key in flags:
            return value == "True"
        if key in text:
            return value
        return float(value) if key in floats else int(value)

    with open(path, newline="") as f:
        return [{k: typed(k, v) for k, v in row.items()} for row in csv.DictReader(f)]


def markdown_table(rows, columns):
    """A Markdown table of `rows` (dicts) with one column per name in `columns`."""
    lines = ["| " + " | ".join(columns) + " |", "|" + "---|" * len(columns)]
    for r in rows:
        lines.append("| " + " | ".join(str(r.get(c, "")) for c in columns) + " |")
    return "\n".join(lines)


def interval(values):
    """Mean and half-width of the 95 % t interval (0 for a single value)."""
    mean = statistics.mean(values)
    if len(values) < 2:
        return mean, 0.0
    half = stats.t.ppf(0.975, len(values) - 1) * statistics.stdev(values) / len(values) ** 0.5
    return mean, half
