#!/usr/bin/python3
"""The coverage table of docs/estimator.md, from a sweep of `assemble` runs
(experiments/estimator-coverage.yaml): per rate set (and per shape with --by-shape), the share
of stages whose true time left lies inside the paper's 95 % interval (stages.csv
gamma_low..gamma_high) and inside the calibrated one (calibrated_low..calibrated_high), and
each estimate's mean relative error |estimate - truth| / truth.

The truth of a stage is the run's total time minus the stage's time (stages.csv t): the time
from that stage to the last arrival. Stages are pooled over the runs of a group; `runs cov.`
is the mean of the runs' own coverage with its 95 % t interval (stages of one run share their
truth, so the runs are the independent units).

    scripts/estimator_coverage.py out/sweeps/estimator-coverage [--by-shape]
"""
import argparse
import csv
import json
import sys
from collections import defaultdict
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))
import study_common  # noqa: E402  (t intervals)


def run_stages(run_dir):
    """(stages, in paper's, in calibrated, paper's error sum, calibrated error sum)."""
    summary = json.loads((run_dir / "summary.json").read_text())
    if not summary.get("complete"):
        return None
    total = float(summary["total_time"])
    n = inp = inc = 0
    errp = errc = 0.0
    with open(run_dir / "stages.csv", newline="") as f:
        for row in csv.DictReader(f):
            truth = total - float(row["t"])
            if truth <= 0 or row["gamma_low"] == "" or row["calibrated_low"] == "":
                continue
            n += 1
            inp += float(row["gamma_low"]) <= truth <= float(row["gamma_high"])
            inc += float(row["calibrated_low"]) <= truth <= float(row["calibrated_high"])
            errp += abs(float(row["estimate"]) - truth) / truth
            errc += abs(float(row["calibrated_estimate"]) - truth) / truth
    return n, inp, inc, errp, errc


def main():
    p = argparse.ArgumentParser(description=__doc__,
                                formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("sweep", help="the sweep's folder (scripts/sweep.sh --out)")
    p.add_argument("--by-shape", action="store_true", help="one row per rate set and shape")
    a = p.parse_args()
    runs = Path(a.sweep) / "runs"
    if not runs.is_dir():
        sys.exit(f"estimator_coverage: {runs}: no such folder (run scripts/sweep.sh first)")
    groups = defaultdict(list)
    # Every finished run of the sweep (its status file written), complete or not.
    for status in sorted(runs.glob("*/seed-*.status.json")):
        if json.loads(status.read_text()).get("status") != "ok":
            continue
        run_dir = status.parent / status.name.removesuffix(".status.json")
        summary = json.loads((run_dir / "summary.json").read_text())
        r = run_stages(run_dir)
        if r is None or r[0] == 0:
            continue
        rates = summary["rates"]["name"]
        key = (rates, summary["shape"]) if a.by_shape else (rates,)
        groups[key].append(r)
    order = {"experimental": 0, "case1": 1, "case2": 2, "case3": 3}
    head = ("rates", "shape") if a.by_shape else ("rates",)
    cols = head + ("runs", "stages", "paper in 95 %", "calibrated in 95 %",
                   "calibrated runs cov.", "paper MRE", "calibrated MRE")
    rows = []
    for key in sorted(groups, key=lambda k: (order.get(k[0], 9),) + k):
        g = groups[key]
        stages = sum(r[0] for r in g)
        mean, half = study_common.interval([r[2] / r[0] for r in g])
        rows.append(dict(zip(cols, key + (
            len(g), stages, f"{sum(r[1] for r in g) / stages:.3f}",
            f"{sum(r[2] for r in g) / stages:.3f}", f"{mean:.3f} ± {half:.3f}",
            f"{sum(r[3] for r in g) / stages:.3f}", f"{sum(r[4] for r in g) / stages:.3f}"))))
    print(study_common.markdown_table(rows, cols))


if __name__ == "__main__":
    main()
