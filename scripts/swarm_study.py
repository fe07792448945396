#!/usr/bin/env python3
"""Swarm study: completion time against robot count and failure rate, over seeds.

Runs `swarmbuild swarm` for every (robots, failure rate, seed), checks each run independently
(scripts/verify_run.py on placements.csv, and `swarmbuild replay --check` on the log), writes
OUT/swarm_study.csv
(one row per run), OUT/swarm_study.md (means per setting) and OUT/completion_time.png (mean
completion time against robot count, one line per failure rate, with the seeds' spread).
"""
import csv
import json
import statistics
import subprocess
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))
import study_common  # noqa: E402  (the study scripts' common flags)
import verify_run  # noqa: E402  (the independent rule check, next to this script)


def main():
    p = study_common.parser(__doc__, seeds=3, out="out/swarm-study")
    p.add_argument("--robots", default="1,3,10,30,100,300")
    p.add_argument("--failure-rates", default="0,0.5,2", help="failures per robot-hour")
    p.add_argument("--failure-mode", default="vanish", choices=["stall", "vanish"],
                   help="vanish by default: a stalled robot in a target cell blocks it for ever")
    p.add_argument("--extra", default="", help="more flags for swarmbuild swarm")
    a = p.parse_args()
    out = Path(a.out)
    out.mkdir(parents=True, exist_ok=True)
    robots = [int(x) for x in a.robots.split(",")]
    rates = [float(x) for x in a.failure_rates.split(",")]

    rows = []
    for rate in rates:
        for n in robots:
            for seed in range(1, a.seeds + 1):
                run_dir = out / "runs" / f"{a.shape}-r{n}-f{rate}-s{seed}"
                cmd = [a.binary, "swarm", "--shape", a.shape, "--robots", str(n),
                       "--robot-failure-rate", str(rate), "--failure-mode", a.failure_mode,
                       "--seed", str(seed), "--out", str(run_dir), "--quiet"] + a.extra.split()
                proc = subprocess.run(cmd, capture_output=True, text=True)
                if proc.returncode not in (0, 3):
                    sys.exit(f"failed ({proc.returncode}): {' '.join(cmd)}\n{proc.stderr}")
                s = json.loads((run_dir / "summary.json").read_text())
                problems, _, _, _ = verify_run.verify(run_dir)
                replay = subprocess.run([a.binary, "replay", str(run_dir / "events.lcm"),
                                         "--check", "--threads", "1"],
                                        capture_output=True, text=True)
                rows.append({
                    "shape": a.shape, "robots": n, "failure_rate": rate, "seed": seed,
                    "complete": s["complete"], "stop_reason": s["stop_reason"],
                    "placed": s["placed"], "total_time": round(s["total_time"], 3),
                    "time_per_cube": round(s["time_per_cube"], 4),
                    "robots_failed": s["robots_failed"], "dead_states": s["dead_states"],
                    "invalid_placements": s["invalid_placements"],
                    "wall_seconds": round(s["wall_seconds"], 3),
                    "verify_problems": len(problems),
                    "replay_check": "ok" if replay.returncode == 0 else "FAILED",
                })
                print(f"robots {n:4d} failure {rate:g}/h seed {seed}: {s['stop_reason']}, "
                      f"{s['placed']} cubes in {s['total_time']:.0f} s "
                      f"({s['wall_seconds']:.2f} s wall)", flush=True)

    with open(out / "swarm_study.csv", "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=list(rows[0].keys()))
        w.writeheader()
        w.writerows(rows)

    lines = ["| robots | failure rate /h | runs | complete | mean completion time (s) | "
             "s per cube | robots failed | dead states | illegal | verify problems | "
             "replay --check failed |",
             "|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|"]
    series = {}
    for rate in rates:
        for n in robots:
            sel = [r for r in rows if r["robots"] == n and r["failure_rate"] == rate]
            done = [r for r in sel if r["complete"]]
            mean_t = statistics.mean(r["total_time"] for r in done) if done else float("nan")
            sd_t = statistics.stdev(r["total_time"] for r in done) if len(done) > 1 else 0.0
            series.setdefault(rate, []).append((n, mean_t, sd_t))
            lines.append(
                f"| {n} | {rate:g} | {len(sel)} | {len(done)} | {mean_t:.0f} | "
                f"{statistics.mean(r['time_per_cube'] for r in sel):.2f} | "
                f"{statistics.mean(r['robots_failed'] for r in sel):.1f} | "
                f"{sum(r['dead_states'] for r in sel)} | "
                f"{sum(r['invalid_placements'] for r in sel)} | "
                f"{sum(r['verify_problems'] for r in sel)} | "
                f"{sum(r['replay_check'] != 'ok' for r in sel)} |")
    table = "\n".join(lines)
    (out / "swarm_study.md").write_text(table + "\n")
    print(table)

    try:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        print("matplotlib is missing (scripts/install_deps.sh installs python3-matplotlib): "
              "no plot", file=sys.stderr)
        return
    fig, ax = plt.subplots(figsize=(6.4, 4.2))
    for rate, pts in series.items():
        xs = [n for n, m, _ in pts if m == m]
        ms = [m for n, m, _ in pts if m == m]
        sds = [sd for n, m, sd in pts if m == m]
        ax.errorbar(xs, ms, yerr=sds, marker="o", capsize=3, label=f"{rate:g} failures / robot-h")
    ax.set_xscale("log")
    ax.set_yscale("log")
    ax.set_xlabel("robots")
    ax.set_ylabel("completion time (simulated s)")
    ax.set_title(f"swarmbuild swarm: {a.shape}, mean over {a.seeds} seeds")
    ax.grid(True, which="both", alpha=0.3)
    ax.legend()
    fig.tight_layout()
    fig.savefig(out / "completion_time.png", dpi=120)
    print(f"plot: {out / 'completion_time.png'}")


if __name__ == "__main__":
    main()
