#!/usr/bin/env python3
"""The figures the docs quote from an experiment's sweep, read from its summary.csv and runs.csv.

  scripts/study_values.py STUDY SWEEP_DIR [--table]

STUDY is site-safety-price, site-safety-stress or swarm-study (the files in experiments/; their
sweeps write SWEEP_DIR, by default out/sweeps/STUDY), or failure-study (scripts/failure_study.py's
folder, by default out/failure-study). Prints `name=value` lines, as a
check-values marker of the docs reads them, or with --table the study's Markdown table
(site-safety-price only). Nothing is run: the sweep must have been run first.
"""
import csv
import sys
from pathlib import Path


def rows(path):
    try:
        with open(path, newline="") as f:
            return list(csv.DictReader(f))
    except OSError as e:
        sys.exit(f"study_values: {path}: {e.strerror}")


def interval(row, result, fmt):
    """A mean and its 95 % interval as the docs write them: 0.927 [0.861, 0.993]."""
    return (f"{float(row[result + '_mean']):{fmt}} [{float(row[result + '_ci_low']):{fmt}}, "
            f"{float(row[result + '_ci_high']):{fmt}}]")


def runs_ok(runs):
    return {"runs": len(runs), "ok": sum(r["status"] == "ok" for r in runs)}


def site_safety_price(sweep, table):
    summary = rows(sweep / "summary.csv")
    by = {(r["shape"], r["site-safety"]): r for r in summary}
    shapes = list(dict.fromkeys(r["shape"] for r in summary))
    if table:
        print("| shape | cubes | s/cube none | s/cube joint | change | sites/stage none "
              "| sites/stage joint |")
        print("|---|---:|---:|---:|---:|---:|---:|")
    values = {}
    for shape in shapes:
        none, joint = by[(shape, "none")], by[(shape, "joint")]
        a, b = float(none["time_per_cube_mean"]), float(joint["time_per_cube_mean"])
        change = (b / a - 1) * 100
        if table:
            print(f"| {shape} | {int(float(none['cubes_mean']))} | {a:.3f} | {b:.3f} | "
                  f"{change:+.1f} % | {float(none['mean_sites_per_stage_mean']):.2f} | "
                  f"{float(joint['mean_sites_per_stage_mean']):.2f} |")
        values[f"{shape}_change"] = change
        for safety, row in (("none", none), ("joint", joint)):
            values[f"{shape}_{safety}"] = interval(row, "time_per_cube", ".3f")
    if table:
        return
    runs = rows(sweep / "runs.csv")
    print(f"runs={len(runs)}")
    print(f"conditions={len(summary)}")
    print(f"seeds={len({r['seed'] for r in runs})}")
    print(f"ok=All {runs_ok(runs)['ok']} were ok")
    for name in ("hand_none", "hand_joint", "wall_none", "wall_joint"):
        print(f"{name}={values[name]}")
    largest = max(shapes, key=lambda shape: abs(values[f"{shape}_change"]))
    print(f"largest=the {largest}'s, {values[f'{largest}_change']:+.1f} %")


def swarm_study(sweep, _):
    summary = rows(sweep / "summary.csv")
    runs = rows(sweep / "runs.csv")
    print(f"runs={len(runs)}")
    print(f"conditions={len(summary)}")
    print(f"seeds={len({r['seed'] for r in runs})}")
    print(f"ok=All {runs_ok(runs)['ok']} were ok")
    print(f"dead_states={sum(int(float(r['dead_states'] or 0)) for r in runs)} dead states")
    by = {(int(r["robots"]), float(r["robot-failure-rate"])): r for r in summary}
    print(f"robots_1={interval(by[(1, 0.0)], 'total_time', ',.0f').replace(' [', ' s [', 1)}")
    for robots in (10, 100, 300):
        print(f"robots_{robots}={float(by[(robots, 0.0)]['total_time_mean']):,.0f} s with {robots}")
    completed = {k: int(float(r["completion_rate"]) * float(r["n"]) + 0.5) for k, r in by.items()}
    half = [(n, completed[(n, 0.5)], int(by[(n, 0.5)]["n"])) for n, rate in by if rate == 0.5]
    least_all = min(n for n, c, total in half if c == total)
    if all((c == total) == (n >= least_all) for n, c, total in half) and \
            all(c == 0 for n, c, _ in half if n < least_all):
        print(f"half_rate=every run with {least_all} robots or more completed")
    print(f"rate_2_completed=only {sum(c for (n, rate), c in completed.items() if rate == 2.0)} run")
    free = {n: float(r["total_time_mean"]) for (n, rate), r in by.items() if rate == 0.0}
    best = min(free, key=free.get)
    print(f"best=best near {best} ({free[best]:,.0f} s)")
    print(f"most=at {max(free)} ({free[max(free)]:,.0f} s)")


def site_safety_stress(sweep, _):
    runs = rows(sweep / "runs.csv")
    print(f"runs={len(runs)} runs")
    print(f"completed=All {sum(r['complete'] == 'True' for r in runs)} completed")
    print(f"dead={sum(int(float(r['dead_states'] or 0)) for r in runs)} dead")
    print(f"illegal={sum(int(float(r['invalid_placements'] or 0)) for r in runs)} illegal")
    hand = [r for r in runs if r["shape"] == "hand" and r["robots"] == "1000"]

    def mean_per_cube(delay, loss):
        times = [float(r["time_per_cube"]) for r in hand
                 if float(r["message-delay"]) == delay and float(r["message-loss"]) == loss]
        return sum(times) / len(times)
    print(f"fast={mean_per_cube(0.5, 0):.3f} s of simulated time")
    print(f"slow={mean_per_cube(30, 0.6):.2f} s per cube")
    print(f"outstanding=Up to {max(int(float(r['max_outstanding'])) for r in runs)} sites")


def failure_study(out, _):
    """docs/swarm.md's prose on failures, from scripts/failure_study.py's failures.csv."""
    runs = rows(out / "failures.csv")
    stays = [r for r in runs if float(r["failure_rate"]) == 2 and r["mode"] == "stall-stays"]
    done = [int(r["robots_failed"]) for r in stays if r["stop_reason"] == "complete"]
    stopped = [int(r["robots_failed"]) for r in stays if r["stop_reason"] != "complete"]
    print(f"failed_complete={min(done)} to {max(done)} fail")
    print(f"failed_stopped=over {min(stopped) // 100 * 100:,} in those that stop")
    low = [r for r in runs if float(r["failure_rate"]) == 0.5 and r["mode"] == "stall-stays"]
    print(f"unbuildable=everything but {sum(int(r['unbuildable']) for r in low) / len(low):.1f} cells")
    rest = [r for r in stays if r["stop_reason"] == "complete"]
    print(f"rest={len(rest)} of {len(stays)} do")
    moved = sum(int(r["doors_moved"]) for r in stays) / len(stays)
    print(f"moved={moved:.1f} times per run")
    print(f"other=the other {len(stays) - len(rest)} stop")

    def shut(r):
        return int(r["depots"]) > 0 and int(r["doors_held"]) == int(r["depots"])
    held = [r for r in runs if shut(r)]
    print(f"held={len(held)} of them stop with no progress")
    if held and all(r["stop_reason"] == "no progress" for r in held):
        print(f"depots=every one of the {'/'.join(sorted({r['depots'] for r in held}))} depots")
    blocked = [r for r in stays if r["stop_reason"] == "blocked by stalled robots"]
    print(f"blocked={len(blocked)} ends `blocked by stalled robots`")
    others = [r for r in runs if r not in held]
    print(f"others=Among the {len(others)} other runs, "
          f"{'none' if not any(map(shut, others)) else 'some'} ends")


STUDIES = {"site-safety-price": site_safety_price, "site-safety-stress": site_safety_stress,
           "swarm-study": swarm_study, "failure-study": failure_study}


def main(argv):
    args = [a for a in argv if a != "--table"]
    if len(args) != 2 or args[0] not in STUDIES:
        print(f"study_values: usage: study_values.py {'|'.join(STUDIES)} SWEEP_DIR [--table]",
              file=sys.stderr)
        return 2
    STUDIES[args[0]](Path(args[1]), "--table" in argv)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
