#!/usr/bin/env python3
"""Controller study: completion time of the swarm's robot controllers, side by side.

Runs `swarmbuild swarm --controller C` for every (controller, robot count, seed), checks each
run independently (scripts/verify_run.py on placements.csv), and writes OUT/controllers.csv (one
row per run) and OUT/controllers.md: per setting, the mean completion time with its 95 %
confidence interval (Student's t over the seeds; scipy.stats) and the difference between the
controllers on the same seeds (a paired interval). docs/swarm.md's table is this script's
output with the defaults.
"""
import sys
from pathlib import Path


sys.path.insert(0, str(Path(__file__).resolve().parent))
import study_common  # noqa: E402  (the study scripts' common flags)



def main():
    p = study_common.parser(__doc__, seeds=5, out="out/controller-study")
    p.add_argument("--robots", default="30,100")
    p.add_argument("--controllers", default="nearest,oldest")
    p.add_argument("--extra", default="", help="more flags for swarmbuild swarm")
    a = p.parse_args()
    out, robots, controllers, seeds = study_common.swarm_grid(a)

    rows = []
    for n in robots:
        for controller in controllers:
            for seed in seeds:
                run_dir = out / "runs" / f"{a.shape}-{controller}-r{n}-s{seed}"
                s, problems = study_common.swarm_run(
                    a.binary, run_dir, ["--shape", a.shape, "--robots", str(n), "--controller",
                                        controller, "--seed", str(seed)] + a.extra.split())
                rows.append({
                    "shape": a.shape, "controller": controller, "robots": n, "seed": seed,
                    "complete": s["complete"], "stop_reason": s["stop_reason"],
                    "placed": s["placed"], "total_time": round(s["total_time"], 3),
                    "dead_states": s["dead_states"], "verify_problems": len(problems),
                    "motion_plans": s["motion_plans"],
                })
                print(f"{controller:8s} robots {n:4d} seed {seed}: {s['stop_reason']}, "
                      f"{s['placed']} cubes in {s['total_time']:.0f} s", flush=True)

    study_common.write_rows(out / "controllers.csv", rows)

    def times(controller, n):
        return [r["total_time"] for r in rows
                if r["controller"] == controller and r["robots"] == n and r["complete"]]

    lines = ["| robots | controller | runs complete | mean completion time (s), 95 % CI | "
             "dead states | verify problems |", "|---:|---|---:|---:|---:|---:|"]
    for n in robots:
        for controller in controllers:
            sel = [r for r in rows if r["controller"] == controller and r["robots"] == n]
            t = times(controller, n)
            cell = "n/a"
            if t:
                mean, half = study_common.interval(t)
                cell = f"{mean:,.0f} ± {half:,.0f}"
            lines.append(f"| {n} | {controller} | {len(t)} of {len(sel)} | {cell} | "
                         f"{sum(r['dead_states'] for r in sel)} | "
                         f"{sum(r['verify_problems'] for r in sel)} |")
    if len(controllers) == 2:
        first, second = controllers
        lines += ["", f"Paired difference, {second} minus {first}, on the same seeds:", "",
                  "| robots | mean difference (s), 95 % CI |", "|---:|---:|"]
        for n in robots:
            by_seed = {}
            for r in rows:
                if r["robots"] == n and r["complete"]:
                    by_seed.setdefault(r["seed"], {})[r["controller"]] = r["total_time"]
            diffs = [v[second] - v[first] for v in by_seed.values() if len(v) == 2]
            if diffs:
                mean, half = study_common.interval(diffs)
                lines.append(f"| {n} | {mean:+,.0f} ± {half:,.0f} |")
    table = "\n".join(lines)
    (out / "controllers.md").write_text(table + "\n")
    print(table)


if __name__ == "__main__":
    main()
