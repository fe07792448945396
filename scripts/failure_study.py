#!/usr/bin/env python3
"""Failure study: robots that fail while the swarm builds, stall against vanish.

Runs `swarmbuild swarm` for every (failure rate, failure mode, seed) with failed robots
replaced from a depot after --replace-after seconds. Modes: `vanish` (a failed robot leaves the
lattice), `stall` (it stays where it died, an obstacle, until a rescuer carries it off after
--rescue-after seconds) and `stall-stays` (no rescue: a target cell it stands in is given up
and reported in summary.json's unbuildable_cells, the rest is built). Each run is checked
independently (scripts/verify_run.py on placements.csv). Writes OUT/failures.csv (one row per
run) and OUT/failures.md: per setting, the runs complete (every target cell built), the cubes
built and the completion time, means with 95 % t intervals over the seeds, and the runs that
ended with a failed robot standing on every depot's door (summary.json's `depots` and
`depot_doors_held`; a robot stalled for good on a door moves that door, `depot_doors_moved`). docs/swarm.md's failure table is this script's output with the defaults.
"""
import sys
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path


sys.path.insert(0, str(Path(__file__).resolve().parent))
import study_common  # noqa: E402  (the study scripts' common flags)

# Each mode's flags; None stands for the study's --rescue-after.
MODES = {
    "vanish": ["--failure-mode", "vanish"],
    "stall": ["--failure-mode", "stall", "--rescue-after", None],
    "stall-stays": ["--failure-mode", "stall", "--rescue-after", "-1"],
}


def main():
    p = study_common.parser(__doc__, seeds=10, out="out/failure-study")
    p.add_argument("--robots", type=int, default=100)
    p.add_argument("--rates", default="0.5,2", help="failures per robot-hour")
    p.add_argument("--modes", default="vanish,stall,stall-stays")
    p.add_argument("--replace-after", default="120")
    p.add_argument("--rescue-after", default="120", help="seconds, for the stall mode")
    p.add_argument("--jobs", type=int, default=2, help="runs at once")
    p.add_argument("--extra", default="", help="more flags for swarmbuild swarm")
    p.add_argument("--report-only", action="store_true",
                   help="no runs: the table again from OUT/failures.csv")
    a = p.parse_args()
    out = Path(a.out)
    out.mkdir(parents=True, exist_ok=True)
    rates = a.rates.split(",")
    modes = a.modes.split(",")
    for m in modes:
        if m not in MODES:
            sys.exit(f"failure_study.py: --modes: unknown mode {m!r} (expected one of "
                     f"{', '.join(MODES)})")
    seeds = range(1, a.seeds + 1)

    def one(setting):
        rate, mode, seed = setting
        run_dir = out / "runs" / f"{a.shape}-r{a.robots}-f{rate}-{mode}-s{seed}"
        flags = ["--shape", a.shape, "--robots", str(a.robots), "--robot-failure-rate", rate,
                 "--replace-after", a.replace_after, "--seed", str(seed)]
        flags += [a.rescue_after if f is None else f for f in MODES[mode]] + a.extra.split()
        s, problems = study_common.swarm_run(a.binary, run_dir, flags)
        built = s["initially_assembled"] + s["placed"]
        row = {
            "shape": a.shape, "robots": a.robots, "failure_rate": float(rate), "mode": mode,
            "seed": seed, "complete": s["complete"] and built == s["cubes"],
            "stop_reason": s["stop_reason"], "built": built, "cubes": s["cubes"],
            "unbuildable": len(s["unbuildable_cells"]), "total_time": round(s["total_time"], 3),
            "robots_failed": s["robots_failed"], "robots_rescued": s["robots_rescued"],
            "dead_states": s["dead_states"], "verify_problems": len(problems),
            "depots": s["depots"], "doors_held": s["depot_doors_held"],
            "doors_moved": s["depot_doors_moved"],
        }
        print(f"rate {rate:4s} {mode:11s} seed {seed:2d}: {s['stop_reason']}, {built} of "
              f"{s['cubes']} cubes in {s['total_time']:.0f} s", flush=True)
        return row

    if a.report_only:
        rows = study_common.read_rows(
            out / "failures.csv", text=("shape", "mode", "stop_reason"),
            floats=("failure_rate", "total_time"), flags=("complete",))
    else:
        settings = [(rate, mode, seed) for rate in rates for mode in modes for seed in seeds]
        with ThreadPoolExecutor(max_workers=a.jobs) as pool:
            rows = list(pool.map(one, settings))
        study_common.write_rows(out / "failures.csv", rows)

    def cell(values, fmt="{:,.0f}"):
        if not values:
            return "n/a"
        mean, half = study_common.interval(values)
        return f"{fmt.format(mean)} ± {fmt.format(half)}"

    lines = ["| failures per robot-hour | mode | every cell built | the rest built | "
             "cubes built | time (s) | unbuildable cells | doors moved | every door held | "
             "dead states | verify problems |",
             "|---:|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|"]
    for rate in rates:
        for mode in modes:
            sel = [r for r in rows if r["failure_rate"] == float(rate) and r["mode"] == mode]
            complete = sum(1 for r in sel if r["complete"])
            rest = sum(1 for r in sel if r["stop_reason"] == "complete")
            shut = sum(1 for r in sel if r["depots"] > 0 and r["doors_held"] == r["depots"])
            lines.append(
                f"| {rate} | {mode} | {complete} of {len(sel)} | {rest} of {len(sel)} | "
                f"{cell([r['built'] for r in sel])} | {cell([r['total_time'] for r in sel])} | "
                f"{cell([r['unbuildable'] for r in sel], '{:.1f}')} | "
                f"{cell([r['doors_moved'] for r in sel], '{:.1f}')} | {shut} of {len(sel)} | "
                f"{sum(r['dead_states'] for r in sel)} | "
                f"{sum(r['verify_problems'] for r in sel)} |")
    table = "\n".join(lines)
    (out / "failures.md").write_text(table + "\n")
    print(table)


if __name__ == "__main__":
    main()
