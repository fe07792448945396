#!/usr/bin/python3
"""Writes docs/swarm-results.md from the swarm sweeps' summary.csv files.

    scripts/swarm_results.sh            runs the sweeps (only what is missing) and this script
    scripts/swarm_results.py [--sweeps out/sweeps] [--out docs/swarm-results.md]

Every figure in the page comes from the sweeps' tables (scripts/sweep/report.py: mean and 95 %
Student-t interval per condition); the sentences that compare conditions are computed here.
"""
import argparse
import math
import sys
from pathlib import Path

import pandas as pd

SWEEPS = {
    "swarm-robots": "experiments/swarm-robots.yaml",
    "swarm-robots-pyramid": "experiments/swarm-robots-pyramid.yaml",
    "swarm-loss": "experiments/swarm-loss.yaml",
    "swarm-delay": "experiments/swarm-delay.yaml",
    "swarm-failures": "experiments/swarm-failures.yaml",
}


def cell(row, key, digits=0):
    """`mean [low, high]` of a result, or the Kaplan-Meier median where runs did not finish."""
    mean = row.get(f"{key}_mean", math.nan)
    low, high = row.get(f"{key}_ci_low", math.nan), row.get(f"{key}_ci_high", math.nan)
    if key == "total_time" and bool(row.get("survival", False)):
        return f"median {row['total_time_km_median']:,.{digits}f} (unfinished runs)"
    if pd.isna(mean):
        return "-"
    if pd.isna(low):
        return f"{mean:,.{digits}f}"
    return f"{mean:,.{digits}f} [{low:,.{digits}f}, {high:,.{digits}f}]"


def load(sweeps, name):
    path = sweeps / name / "summary.csv"
    if not path.exists():
        sys.exit(f"swarm_results: {path} is missing: run scripts/sweep.sh {SWEEPS[name]} first")
    return pd.read_csv(path)


def robots_section(summary, shape):
    s = summary.sort_values("robots")
    lines = [
        f"### {shape}",
        "",
        "| robots | runs | complete | total time, s | time per cube, s | utilisation |",
        "|---:|---:|---:|---:|---:|---:|",
    ]
    for _, r in s.iterrows():
        lines.append(
            f"| {int(r['robots']):,} | {int(r['n'])} | {r['completion_rate']:.0%} | "
            f"{cell(r, 'total_time')} | {cell(r, 'time_per_cube', 2)} | "
            f"{cell(r, 'robot_utilisation', 2)} |")
    best = s.loc[s["total_time_mean"].idxmin()]
    beyond = s[s["robots"] > best["robots"]]
    lines.append("")
    lines.append(
        f"The quickest count is {int(best['robots']):,} robots "
        f"({best['total_time_mean']:,.0f} s on average).")
    if len(beyond):
        worst = beyond.loc[beyond["total_time_mean"].idxmax()]
        ratio = worst["total_time_mean"] / best["total_time_mean"]
        lines[-1] += (
            f" Beyond it, the slowest is {int(worst['robots']):,} robots at {ratio:.2f} times "
            f"that time; {'every' if (beyond['completion_rate'] == 1).all() else 'not every'} "
            "run beyond it completes.")
    lines.append("")
    return lines


def value(x):
    """A grid value as the page writes it: numbers short (`0.5`), words as they are."""
    return f"{x:g}" if isinstance(x, (int, float)) else str(x)


def grid_section(summary, keys, results):
    header = "| " + " | ".join(keys) + " | runs | complete | " + " | ".join(
        label for label, _, _ in results) + " |"
    lines = [header, "|" + "---:|" * (len(keys) + 2 + len(results))]
    for _, r in summary.sort_values(keys).iterrows():
        values = " | ".join(value(r[k]) for k in keys)
        res = " | ".join(cell(r, key, digits) for _, key, digits in results)
        lines.append(f"| {values} | {int(r['n'])} | {r['completion_rate']:.0%} | {res} |")
    base = summary.sort_values(keys).iloc[0]
    worst = summary.loc[summary["total_time_mean"].idxmax()]
    lines += ["", (
        f"Against the first row ({', '.join(f'{k} {value(base[k])}' for k in keys)}: "
        f"{base['total_time_mean']:,.0f} s), the slowest condition "
        f"({', '.join(f'{k} {value(worst[k])}' for k in keys)}) takes "
        f"{worst['total_time_mean'] / base['total_time_mean']:.2f} times as long."), ""]
    return lines


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--sweeps", type=Path, default=Path("out/sweeps"))
    ap.add_argument("--out", type=Path, default=Path("docs/swarm-results.md"))
    a = ap.parse_args()
    robots = load(a.sweeps, "swarm-robots")
    pyramid = load(a.sweeps, "swarm-robots-pyramid")
    loss = load(a.sweeps, "swarm-loss")
    delay = load(a.sweeps, "swarm-delay")
    failures = load(a.sweeps, "swarm-failures")
    seeds = int(robots["n"].max())
    lines = [
        "# Swarm results",
        "",
        "What a swarm researcher asks first: how the build time changes with the number of",
        "robots, with lost messages, with late ones and with robots that fail. Each figure is",
        "the mean over the seeds of its condition, with its 95 % Student-t interval in brackets,",
        "from the experiment files named in each section, run through the sweep workflow",
        "(`docs/experiments.md`). The page is written by a script, from the sweeps'",
        "`summary.csv`:",
        "",
        "```sh",
        "scripts/swarm_results.sh      # runs the five sweeps (only what is missing), then writes this page",
        "```",
        "<!-- check-file-slow: scripts/swarm_results.sh --doc {out} -->",
        "",
        "Robot utilisation is the share of the robots' time spent out on the work area rather",
        "than in a depot. The default controller (`waiting`, `docs/swarm.md`) keeps robots that",
        "the sites cannot use in their depots.",
        "",
        f"## Robot count ({seeds} seeds each)",
        "",
        "`experiments/swarm-robots.yaml` (the hand, 619 cubes) and",
        "`experiments/swarm-robots-pyramid.yaml` (the stepped pyramid, 2,300 cubes).",
        "",
    ]
    lines += robots_section(robots, "hand")
    lines += robots_section(pyramid, "pyramid")
    lines += [
        "## Message loss (100 robots on the hand)",
        "",
        "`experiments/swarm-loss.yaml`: `message-loss` is the probability that a cache misses a",
        "site set, `report-loss` that a placement report or its acknowledgement is lost (reports",
        "are sent again until acknowledged).",
        "",
    ]
    lines += grid_section(loss, ["message-loss", "report-loss"],
                          [("total time, s", "total_time", 0),
                           ("messages lost", "messages_lost", 0)])
    lines += [
        "## Message delay (100 robots on the hand)",
        "",
        "`experiments/swarm-delay.yaml`: the mean delay of a site set to each cache",
        "(`message-delay`) and of a report or acknowledgement (`report-delay`), seconds.",
        "",
    ]
    lines += grid_section(delay, ["message-delay", "report-delay"],
                          [("total time, s", "total_time", 0),
                           ("time per cube, s", "time_per_cube", 2)])
    lines += [
        "## Robot failures (100 robots on the hand)",
        "",
        "`experiments/swarm-failures.yaml`: each robot fails at `robot-failure-rate` failures",
        "per robot-hour; one that fails either vanishes (`vanish`) or stays where it stood, an",
        "obstacle, until it is carried off 120 s later (`stall`, `--rescue-after 120`). A failed",
        "robot is replaced from a depot 120 s later (`--replace-after 120`). `docs/swarm.md`",
        "adds stalls never rescued and what failed robots on a depot's door do.",
        "",
    ]
    lines += grid_section(failures, ["robot-failure-rate", "failure-mode"],
                          [("total time, s", "total_time", 0),
                           ("time per cube, s", "time_per_cube", 2),
                           ("robots failed", "robots_failed", 0),
                           ("carried off", "robots_rescued", 0)])
    a.out.write_text("\n".join(lines))
    print(f"swarm_results: wrote {a.out}")


if __name__ == "__main__":
    main()
