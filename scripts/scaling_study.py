#!/usr/bin/env python3
"""Scaling study: completion time against the number of robots, for the swarm's controllers.

Runs `swarmbuild swarm --controller C --robots R --seed K` for every (controller, robot count,
seed), checks each run independently (scripts/verify_run.py on placements.csv), and writes, in
OUT:
  scaling.csv         one row per run;
  scaling.md          per (robots, controller): runs complete, mean completion time with its
                      95 % confidence interval (Student's t over the seeds; scipy.stats), the
                      most robots on the lattice at once, depot waits, wall and CPU time and
                      the largest peak memory (summary.json's measurements); then, per
                      controller, the best robot count and how much longer the runs with more
                      robots than that took (the "no collapse" criterion: at most 25 % more,
                      and every run complete);
  completion_time.png the means with their intervals against robots (log scale).
A run that stops without completing (the time limit, --max-time, 20,000 s by default) counts as
incomplete: its time is left out of the means and the criterion fails.
"""
import statistics
import sys
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path


sys.path.insert(0, str(Path(__file__).resolve().parent))
import study_common  # noqa: E402  (the study scripts' common flags)

ALLOWED_SLOWDOWN = 1.25  # beyond the best count, more robots may cost at most 25 % more time



def run_one(a, controller, n, seed, out):
    run_dir = out / "runs" / f"{a.shape}-{controller}-r{n}-s{seed}"
    s, problems = study_common.swarm_run(
        a.binary, run_dir, ["--shape", a.shape, "--robots", str(n), "--controller", controller,
                            "--seed", str(seed), "--max-time", str(a.max_time)] + a.extra.split())
    row = {
        "shape": a.shape, "controller": controller, "robots": n, "seed": seed,
        "complete": s["complete"], "stop_reason": s["stop_reason"], "placed": s["placed"],
        "total_time": round(s["total_time"], 3), "dead_states": s["dead_states"],
        "verify_problems": len(problems), "max_robots_on_lattice": s["max_robots_on_lattice"],
        "depot_waits": s.get("depot_waits", 0), "motion_plans": s["motion_plans"],
        "wall_seconds": round(s["wall_seconds"], 2),
        # The process's own measurements (a build from before these keys gives none).
        "cpu_seconds": round(s["cpu_seconds"], 2) if s.get("cpu_seconds") is not None else None,
        "peak_rss_mib": round(s["peak_rss_mib"], 1) if s.get("peak_rss_mib") is not None else None,
    }
    print(f"{controller:8s} robots {n:5d} seed {seed:2d}: {s['stop_reason']}, {s['placed']} cubes "
          f"in {s['total_time']:.0f} s ({s['wall_seconds']:.1f} s wall)", flush=True)
    return row


def main():
    p = study_common.parser(__doc__, seeds=10, out="out/scaling-study")
    p.add_argument("--robots", default="10,30,100,300,1000,3000")
    p.add_argument("--controllers", default="waiting,nearest")
    p.add_argument("--max-time", type=float, default=20000, help="simulated seconds per run")
    p.add_argument("--jobs", type=int, default=1, help="runs at the same time")
    p.add_argument("--extra", default="", help="more flags for swarmbuild swarm")
    p.add_argument("--report-only", action="store_true",
                   help="no runs: the tables and the plot from OUT/scaling.csv")
    a = p.parse_args()
    out, robots, controllers, seeds = study_common.swarm_grid(a)

    if a.report_only:
        rows = study_common.read_rows(
            out / "scaling.csv", text=("shape", "controller", "stop_reason"),
            floats=("total_time", "wall_seconds", "cpu_seconds", "peak_rss_mib"),
            flags=("complete",))
        rows = [r for r in rows if r["controller"] in controllers and r["robots"] in robots]
    else:
        jobs = [(c, n, k) for n in robots for c in controllers for k in seeds]
        with ThreadPoolExecutor(max_workers=max(1, a.jobs)) as pool:
            rows = list(pool.map(lambda j: run_one(a, j[0], j[1], j[2], out), jobs))
        study_common.write_rows(out / "scaling.csv", rows)

    def select(controller, n):
        return [r for r in rows if r["controller"] == controller and r["robots"] == n]

    lines = ["| robots | controller | runs complete | mean completion time (s), 95 % CI | "
             "most on the lattice (mean) | depot waits (mean) | wall s (mean) | CPU s (mean) | "
             "peak memory, MiB (largest) | dead states | verify problems |",
             "|---:|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|"]

    def measured(sel, key, summarise, spec):
        values = [r[key] for r in sel if r[key] is not None]
        return format(summarise(values), spec) if len(values) == len(sel) else "n/a"
    means = {}
    for n in robots:
        for controller in controllers:
            sel = select(controller, n)
            t = [r["total_time"] for r in sel if r["complete"]]
            cell = "n/a"
            if t:
                mean, half = study_common.interval(t)
                means[(controller, n)] = (mean, half, len(t) == len(sel))
                cell = f"{mean:,.0f} ± {half:,.0f}"
            lines.append(
                f"| {n} | {controller} | {len(t)} of {len(sel)} | {cell} | "
                f"{statistics.mean(r['max_robots_on_lattice'] for r in sel):,.0f} | "
                f"{statistics.mean(r['depot_waits'] for r in sel):,.0f} | "
                f"{statistics.mean(r['wall_seconds'] for r in sel):,.1f} | "
                f"{measured(sel, 'cpu_seconds', statistics.mean, ',.1f')} | "
                f"{measured(sel, 'peak_rss_mib', max, ',.0f')} | "
                f"{sum(r['dead_states'] for r in sel)} | "
                f"{sum(r['verify_problems'] for r in sel)} |")
    lines += ["", f"No collapse (beyond the best count, at most {ALLOWED_SLOWDOWN - 1:.0%} more "
              "time, every run complete):", ""]
    for controller in controllers:
        done = {n: means[(controller, n)] for n in robots if (controller, n) in means}
        if not done:
            lines.append(f"- {controller}: no run complete")
            continue
        best = min(done, key=lambda n: done[n][0])
        beyond = [n for n in robots if n > best]
        ratios = {n: done[n][0] / done[best][0] for n in beyond if n in done}
        incomplete = [n for n in robots if n >= best and not (n in done and done[n][2])]
        worst = max(ratios.values(), default=1.0)
        ok = worst <= ALLOWED_SLOWDOWN and not incomplete
        detail = ", ".join(f"{n}: {ratios[n]:.2f}x" for n in ratios) or "none"
        lines.append(f"- {controller}: best at {best} robots ({done[best][0]:,.0f} s); beyond it "
                     f"{detail}; incomplete at {incomplete or 'none'}: "
                     f"{'holds' if ok else 'fails'}")
    table = "\n".join(lines)
    (out / "scaling.md").write_text(table + "\n")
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
    for controller in controllers:
        xs = [n for n in robots if (controller, n) in means]
        ax.errorbar(xs, [means[(controller, n)][0] for n in xs],
                    yerr=[means[(controller, n)][1] for n in xs], marker="o", capsize=3,
                    label=controller)
    ax.set_xscale("log")
    ax.set_xlabel("robots")
    ax.set_ylabel("completion time (simulated s), mean and 95 % CI")
    ax.set_title(f"{a.shape}: completion time against robots ({a.seeds} seeds)")
    ax.legend()
    fig.tight_layout()
    fig.savefig(out / "completion_time.png", dpi=120)


if __name__ == "__main__":
    main()
