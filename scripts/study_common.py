"""What the study scripts and the sweep share: the common flags, t intervals, and Markdown
tables."""
import argparse
import statistics
from pathlib import Path

from scipy import stats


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
