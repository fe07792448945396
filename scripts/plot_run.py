#!/usr/bin/python3
"""Pictures of one run, from its directory: scripts/plot_run.py RUN [--out DIR].

The log is read through `swarmbuild export` (the program: $SWARMBUILD, else build/bin/swarmbuild
beside this script's repository), the rest from the run's summary.json and robots.csv. Writes
PNGs of 800x500 pixels into DIR (default RUN/plots):

  cubes.png           cubes built against simulated time, and the planner's estimate of the
                      time remaining at each stage with its 95 % intervals (sampling: normal;
                      with the arrivals: gamma) against the time that actually remained (the
                      paper's Fig. 12)
  sites.png           promoted sites and candidates per stage
  configurations.png  the configuration mix (k = 1, 2, 3) of the promoted sites per stage
  robots_by_mode.png  (swarm) robots in each mode over time, stacked (from the robot states)
  robots.png          (swarm) trips and give-ups per robot (robots.csv)
  messages.png        (swarm) messages sent, lost and duplicated; reports received, retried
                      (duplicates) and the rest of the planner's counters (summary.json)
  planning_times.png  (swarm) the planner's and OMPL's planning times: mean, median, p95, max

A plot that does not apply to the run is skipped with a line saying why.
"""
import argparse
import json
import os
import subprocess
import sys
import tempfile
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import pandas as pd  # noqa: E402

WIDTH, HEIGHT, DPI = 8, 5, 100  # inches at DPI: 800x500 pixels


def fail(message):
    print(f"plot_run: error: {message}", file=sys.stderr)
    sys.exit(2)


def program():
    """The swarmbuild binary: $SWARMBUILD, else the build directory's."""
    path = os.environ.get("SWARMBUILD") or str(
        Path(__file__).resolve().parent.parent / "build" / "bin" / "swarmbuild")
    if not os.access(path, os.X_OK):
        fail(f"no swarmbuild program at {path} (build it, or set $SWARMBUILD)")
    return path


def export(run, into):
    """The run's tables, by name, through `swarmbuild export`."""
    done = subprocess.run([program(), "export", str(run), "--out", str(into)],
                          capture_output=True, text=True)
    if done.returncode != 0:
        fail(f"swarmbuild export {run}: {done.stderr.strip() or done.stdout.strip()}")
    for line in done.stderr.splitlines():
        print(line, file=sys.stderr)  # warnings (skipped channels)
    return {p.stem: pd.read_csv(p) for p in Path(into).glob("*.csv")}


def figure():
    return plt.subplots(figsize=(WIDTH, HEIGHT), dpi=DPI)


def save(fig, out, name):
    path = out / name
    fig.tight_layout()
    fig.savefig(path, dpi=DPI)
    plt.close(fig)
    print(f"wrote {path}")


def skip(name, why):
    print(f"skipped {name}: {why}")


def plot_cubes(t, out):
    series, stages = t["series"], t["sites"]
    fig, (top, bottom) = plt.subplots(2, 1, figsize=(WIDTH, HEIGHT), dpi=DPI, sharex=True)
    top.step(series["t"], series["cubes_built"], where="post", color="tab:blue")
    top.set_ylabel("cubes built")
    top.grid(alpha=0.3)
    end = series["t"].iloc[-1]
    est = stages[stages["estimate_valid"]]
    if len(est):
        bottom.fill_between(est["t"], est["estimate_gamma_low"], est["estimate_gamma_high"],
                            step="post", color="tab:orange", alpha=0.25,
                            label="95 % with arrivals (gamma)")
        bottom.fill_between(est["t"], est["estimate_normal_low"], est["estimate_normal_high"],
                            step="post", color="tab:orange", alpha=0.6,
                            label="95 % sampling (normal)")
        bottom.step(est["t"], est["estimate_expected"], where="post", color="tab:red",
                    label="estimate")
    bottom.plot([0, end], [end, 0], color="black", linestyle="--", label="actual")
    bottom.set_xlabel("simulated time (s)")
    bottom.set_ylabel("time remaining (s)")
    bottom.legend(fontsize="small")
    bottom.grid(alpha=0.3)
    top.set_title("Cubes built and the planner's estimate of the time remaining")
    save(fig, out, "cubes.png")


def plot_sites(t, out):
    stages = t["sites"]
    fig, ax = figure()
    ax.step(stages["epoch"], stages["num_sites"], where="post", label="promoted sites")
    ax.step(stages["epoch"], stages["candidates"], where="post", label="candidates found",
            alpha=0.7)
    ax.set_xlabel("stage")
    ax.set_ylabel("sites")
    ax.set_title("Sites per stage")
    ax.legend()
    ax.grid(alpha=0.3)
    save(fig, out, "sites.png")


def plot_configurations(t, out):
    sites, stages = t["sites.sites"], t["sites"]
    fig, ax = figure()
    mix = (sites.groupby(["message", "configuration"]).size().unstack(fill_value=0)
           .reindex(index=range(len(stages)), columns=[1, 2, 3], fill_value=0))
    bottom = None
    for k in (1, 2, 3):
        ax.bar(stages["epoch"], mix[k], bottom=bottom, width=1.0, label=f"k = {k}")
        bottom = mix[k] if bottom is None else bottom + mix[k]
    total = mix.sum()
    share = ", ".join(f"k={k}: {total[k] / max(1, total.sum()):.0%}" for k in (1, 2, 3))
    ax.set_xlabel("stage")
    ax.set_ylabel("promoted sites")
    ax.set_title(f"Configuration mix of the promoted sites ({share})")
    ax.legend()
    save(fig, out, "configurations.png")


def plot_modes(t, out):
    series = t["series"]
    modes = [c for c in series.columns if c.startswith("robots_") and c != "robots_on_structure"]
    if series["robots"].max() == 0:
        return skip("robots_by_mode.png", "the log holds no robot states")
    fig, ax = figure()
    ax.stackplot(series["t"], [series[c] for c in modes],
                 labels=[c[len("robots_"):].replace("_", " ") for c in modes], step="post")
    ax.set_xlabel("simulated time (s)")
    ax.set_ylabel("robots")
    ax.set_title("Robots by mode")
    ax.legend(fontsize="small", loc="upper right")
    save(fig, out, "robots_by_mode.png")


def plot_robots(run, out):
    path = run / "robots.csv"
    if not path.exists():
        return skip("robots.png", f"no {path}")
    robots = pd.read_csv(path)
    fig, ax = figure()
    width = 0.4
    ax.bar(robots["robot"] - width / 2, robots["trips"], width, label="trips")
    ax.bar(robots["robot"] + width / 2, robots["give_ups"], width, label="give-ups")
    ax.set_xlabel("robot")
    ax.set_ylabel("count")
    ax.set_title("Trips and give-ups per robot")
    ax.legend()
    save(fig, out, "robots.png")


def plot_messages(summary, out):
    reports = summary.get("reports", {})
    labels = ["sent", "lost", "duplicated"] + [f"reports {k.replace('_', ' ')}" for k in reports]
    values = ([summary.get(f"messages_{k}", 0) for k in ("sent", "lost", "duplicated")] +
              list(reports.values()))
    fig, ax = figure()
    ax.barh(labels, values, color=["tab:blue", "tab:red", "tab:orange"] +
            ["tab:gray"] * len(reports))
    ax.set_xscale("symlog")
    ax.invert_yaxis()
    ax.set_xlabel("messages")
    ax.set_title("Messages lost and retried (reports duplicate: received again)")
    save(fig, out, "messages.png")


def plot_planning_times(summary, out):
    stats = ["mean", "median", "p95", "max"]
    fig, ax = figure()
    width = 0.4
    for i, (key, label) in enumerate([("plan_time_ms", "sampling planner"),
                                      ("motion_plan_time_ms", "OMPL motion plans")]):
        times = summary.get(key) or {}
        xs = [j + (i - 0.5) * width for j in range(len(stats))]
        ax.bar(xs, [times.get(s, 0) or 0 for s in stats], width,
               label=f"{label} ({times.get('count', 0)})")
    ax.set_xticks(range(len(stats)), stats)
    ax.set_ylabel("wall time (ms)")
    ax.set_title("Planning times")
    ax.legend()
    save(fig, out, "planning_times.png")


def main():
    p = argparse.ArgumentParser(description=__doc__,
                                formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("run", help="a run's output directory")
    p.add_argument("--out", help="where the PNGs go (default RUN/plots)")
    args = p.parse_args()
    run = Path(args.run)
    if not (run / "events.lcm").is_file():
        fail(f"{run}: no events.lcm (expected a run's output directory)")
    out = Path(args.out) if args.out else run / "plots"
    try:
        out.mkdir(parents=True, exist_ok=True)
    except OSError as e:
        fail(f"--out {out}: cannot create the directory ({e.strerror})")
    summary = {}
    if (run / "summary.json").exists():
        try:
            summary = json.loads((run / "summary.json").read_text())
        except json.JSONDecodeError as e:
            fail(f"{run / 'summary.json'}: not JSON ({e})")
    with tempfile.TemporaryDirectory(prefix="plot_run.") as tmp:
        tables = export(run, Path(tmp) / "export")
    command = summary.get("command", "")
    print(f"plot_run: {run}: {command or 'a run'}, {len(tables['placement'])} placements, "
          f"{len(tables['sites'])} stages, {tables['series']['t'].iloc[-1]:.1f} s simulated")
    plot_cubes(tables, out)
    plot_sites(tables, out)
    plot_configurations(tables, out)
    if command != "swarm":
        for name in ("robots_by_mode.png", "robots.png", "messages.png", "planning_times.png"):
            skip(name, f"for swarm runs only (this is {command or 'not a swarm run'})")
        return
    plot_modes(tables, out)
    plot_robots(run, out)
    plot_messages(summary, out)
    plot_planning_times(summary, out)


if __name__ == "__main__":
    main()
