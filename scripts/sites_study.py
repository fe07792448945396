#!/usr/bin/env python3
"""More sites for many robots: one swarm run per (robots R, sites N, re-plan window W), S = 10 N.

Runs `swarmbuild swarm --shape SHAPE --robots R --sites N --samples 10N --replan-window W
--threads 1 --seed K [--max-time T] [EXTRA]` under `/usr/bin/time -v` for every R of --robots,
N:W of --runs and seed K of 1..--seeds, into OUT/n{N}-w{W}-s{K}/ (OUT/r{R}-n{N}-w{W}-s{K}/ when
--robots names more than one count; a run whose directory already holds summary.json and
time.txt is kept: a second call resumes). Prints a Markdown table of what each run built
(complete, cubes, simulated seconds, seconds per cube, plans, most robots on the lattice at
once, give-ups), or with --timings what it cost (CPU seconds, user and system, and peak memory,
the maximum resident set size). A run stopped by --max-time is partial: its seconds per cube
are those of the cubes it built. docs/swarm.md's sites tables are this script's output with
the defaults (the sponge) and with the pyramid's flags given there.
"""
import json
import re
import subprocess
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))
import study_common  # noqa: E402  (the study scripts' common flags)


def time_v(path):
    """CPU seconds (user + system) and peak memory in MiB from a `/usr/bin/time -v` report."""
    text = path.read_text()

    def field(name):
        m = re.search(rf"{re.escape(name)}: ([0-9.]+)", text)
        if not m:
            sys.exit(f"sites_study.py: {path}: no '{name}' in it")
        return float(m.group(1))
    cpu = field("User time (seconds)") + field("System time (seconds)")
    return cpu, field("Maximum resident set size (kbytes)") / 1024


def main():
    p = study_common.parser(__doc__, shape="sponge:3", seeds=1, out="out/sites-study")
    p.add_argument("--robots", default="1000", help="robot counts, comma-separated")
    p.add_argument("--runs", default="4:0,16:0,64:0,4:2,16:2,64:2,256:2",
                   help="sites N (S = 10 N) and re-plan window W (simulated seconds), as N:W")
    p.add_argument("--max-time", type=float, default=None, help="simulated seconds per run")
    p.add_argument("--extra", default="", help="more flags for swarmbuild swarm")
    p.add_argument("--timings", action="store_true", help="the runs' CPU time and peak memory")
    a = p.parse_args()
    out = Path(a.out)
    if a.timings:
        print("| robots | sites N | re-plan window, s | seed | CPU s | peak memory |")
        print("|---:|---:|---:|---:|---:|---:|")
    else:
        print("| robots | sites N | samples S | re-plan window, s | seed | complete | cubes | "
              "simulated s | s per cube | plans | most on the lattice | give-ups | dead states | "
              "invalid placements |")
        print("|---:|---:|---:|---:|---:|---|---:|---:|---:|---:|---:|---:|---:|---:|")
    robots = [int(r) for r in a.robots.split(",")]
    grid = [(r, int(n), w, k) for r in robots for n, w in (x.split(":") for x in a.runs.split(","))
            for k in range(1, a.seeds + 1)]
    for r, n, w, k in grid:
        run = out / (f"n{n}-w{w}-s{k}" if len(robots) == 1 else f"r{r}-n{n}-w{w}-s{k}")
        summary, timing = run / "summary.json", run / "time.txt"
        if not (summary.exists() and timing.exists()):
            run.mkdir(parents=True, exist_ok=True)
            cmd = ["/usr/bin/time", "-v", "-o", str(timing), a.binary, "swarm",
                   "--shape", a.shape, "--robots", str(r), "--sites", str(n),
                   "--samples", str(10 * n), "--replan-window", w, "--threads", "1",
                   "--seed", str(k), "--quiet", "--force", "--out", str(run)]
            if a.max_time is not None:
                cmd += ["--max-time", f"{a.max_time:g}"]
            cmd += a.extra.split()
            done = subprocess.run(cmd, capture_output=True, text=True)
            if done.returncode not in (0, 3):
                timing.unlink(missing_ok=True)
                sys.exit(f"sites_study.py: {' '.join(cmd)} exited {done.returncode}: "
                         f"{done.stderr.strip()}")
        s = json.loads(summary.read_text())
        if a.timings:
            cpu, mib = time_v(timing)
            print(f"| {r:,} | {n} | {float(w):g} | {k} | {cpu:.0f} | {mib:.0f} MiB |",
                  flush=True)
        else:
            print(f"| {r:,} | {n} | {10 * n} | {float(w):g} | {k} | "
                  f"{'yes' if s['complete'] else 'no'} | {s['placed']:,} | "
                  f"{s['total_time']:,.1f} | {s['total_time'] / max(1, s['placed']):.2f} | "
                  f"{s['plans']:,} | {s['max_robots_on_lattice']:,} | {s['give_ups']:,} | "
                  f"{s['dead_states']} | {s['invalid_placements']} |",
                  flush=True)


if __name__ == "__main__":
    main()
