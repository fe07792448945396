#!/usr/bin/env python3
"""Turns the planner benchmarks into a results table (scripts/bench.sh runs it).

Adds two whole-program figures that Google Benchmark cannot give: the wall time of one
on-line assembly of the 8,000-cube Menger sponge, and the peak resident memory of one planner
stage on the 85,320-cube pyramid (a separate process, so the figure is that stage's own).
Writes results.json (everything), results.csv (one row per shape) and results.md (the table).
"""
import argparse
import csv
import json
import os
import platform
import resource
import subprocess
import sys
import time


def cpu_model():
    try:
        with open("/proc/cpuinfo") as f:
            for line in f:
                if line.startswith("model name"):
                    return line.split(":", 1)[1].strip()
    except OSError:
        pass
    return platform.processor() or "unknown"


def run_child(args):
    """Runs a command; returns (wall seconds, peak RSS MiB of that child)."""
    before = resource.getrusage(resource.RUSAGE_CHILDREN).ru_maxrss
    start = time.monotonic()
    subprocess.run(args, check=True, stdout=subprocess.DEVNULL)
    wall = time.monotonic() - start
    after = resource.getrusage(resource.RUSAGE_CHILDREN).ru_maxrss
    return wall, max(after, before) / 1024.0


def main():
    p = argparse.ArgumentParser(description=__doc__)
    p.add_argument("--binary", required=True)
    p.add_argument("--bench-json", required=True)
    p.add_argument("--out", required=True)
    a = p.parse_args()

    with open(a.bench_json) as f:
        bench = json.load(f)
    # Each benchmark ran several times (bench.sh: --benchmark_repetitions): the fastest run
    # stands for it, since this machine's speed drifts and only ever slows a run down.
    by_name = {}
    repetitions = {}
    for b in bench["benchmarks"]:
        if b.get("run_type") == "aggregate" or "error_occurred" in b:
            continue
        key = b.get("run_name", b["name"]).split("/min_time")[0].split("/iterations")[0]
        repetitions[key] = repetitions.get(key, 0) + 1
        if key not in by_name or b["real_time"] < by_name[key]["real_time"]:
            by_name[key] = b

    def get(name, key):
        b = by_name.get(name)
        return None if b is None else b.get(key)

    def ns(name):
        # Google Benchmark writes inverted rates (kIsRate | kInvert) in seconds per item.
        value = get(name, "ns_per_removal")
        return None if value is None else value * 1e9

    def seconds(name):
        b = by_name.get(name)
        if b is None:
            return None
        scale = {"ns": 1e-9, "us": 1e-6, "ms": 1e-3, "s": 1.0}[b["time_unit"]]
        return b["real_time"] * scale

    # The 8,000-cube sponge, one on-line assembly end to end (S=40, N=4, both cores).
    sponge_dir = os.path.join(a.out, "sponge")
    sponge_wall, _ = run_child([a.binary, "assemble", "--shape", "sponge:3", "--threads", "2",
                                "--out", sponge_dir, "--quiet", "--force"])
    with open(os.path.join(sponge_dir, "summary.json")) as f:
        sponge = json.load(f)
    # Peak memory of one stage on the 85,320-cube pyramid (nothing built: the largest stage).
    stage_wall, stage_rss = run_child([a.binary, "plan", "--shape", "pyramid:79", "--samples",
                                       "40", "--threads", "2"])

    shapes = [("hand", "hand", 619), ("pyramid_2300", "pyramid", 2300),
              ("sponge_8000", "sponge:3", 8000), ("pyramid_85320", "pyramid:79", 85320)]
    rows = []
    for key, shape, cubes in shapes:
        literal = ns(f"literalSampling/{key}")
        product = ns(f"sampling/{key}")
        rows.append({
            "shape": shape,
            "cubes": cubes,
            "literal_ns_per_removal": literal,
            "product_ns_per_removal": product,
            "ratio": literal / product if literal and product else None,
            "product_samples_per_s": get(f"sampling/{key}", "samples_per_s"),
            "searched_cells_per_removal": get(f"sampling/{key}", "searched_per_removal"),
        })
    literal_hand = seconds("literalAssembly/hand")
    product_hand1 = seconds("onlineAssembly/hand_threads1")
    product_hand2 = seconds("onlineAssembly/hand_threads2")
    smallest = min(r["product_ns_per_removal"] for r in rows if r["product_ns_per_removal"])
    largest = max(r["product_ns_per_removal"] for r in rows if r["product_ns_per_removal"])
    results = {
        "machine": {"cpu": cpu_model(), "cores": os.cpu_count(), "system": platform.platform()},
        "benchmark_context": bench.get("context", {}),
        "repetitions": max(repetitions.values(), default=0),
        "online_assembly_hand": {
            "literal_seconds": literal_hand,
            "product_seconds_1_thread": product_hand1,
            "product_seconds_2_threads": product_hand2,
            "ratio_2_threads": literal_hand / product_hand2 if literal_hand and product_hand2 else None,
        },
        "sampling": rows,
        "ns_per_removal_spread": largest / smallest,
        "stage_85320": {
            "latency_seconds_half_built_2_threads": seconds("stageLatency/pyramid_85320_threads2"),
            "plan_command_wall_seconds_empty_state": stage_wall,
            "peak_rss_mib": stage_rss,
        },
        "sponge_8000_assembly": {"wall_seconds": sponge_wall,
                                 "planner_wall_seconds": sponge["wall_seconds"],
                                 "complete": sponge["complete"], "stages": sponge["stages"]},
    }
    with open(os.path.join(a.out, "results.json"), "w") as f:
        json.dump(results, f, indent=2)
    with open(os.path.join(a.out, "results.csv"), "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=list(rows[0].keys()))
        w.writeheader()
        w.writerows(rows)

    def fmt(x, spec):
        return "n/a" if x is None else format(x, spec)

    lines = [
        f"Machine: {results['machine']['cpu']}, {results['machine']['cores']} cores. "
        f"Each figure is the fastest of {results['repetitions']} runs.",
        "",
        "| shape | cubes | literal ns/removal | product ns/removal | ratio | samples/s | searched cells/removal |",
        "|---|---:|---:|---:|---:|---:|---:|",
    ]
    for r in rows:
        lines.append(f"| {r['shape']} | {r['cubes']} | {fmt(r['literal_ns_per_removal'], '.0f')} | "
                     f"{fmt(r['product_ns_per_removal'], '.1f')} | {fmt(r['ratio'], '.0f')}x | "
                     f"{fmt(r['product_samples_per_s'], '.0f')} | "
                     f"{fmt(r['searched_cells_per_removal'], '.2f')} |")
    o = results["online_assembly_hand"]
    s = results["stage_85320"]
    lines += [
        "",
        f"One on-line assembly of the hand (S=40, N=4, quickest): literal {fmt(o['literal_seconds'], '.2f')} s, "
        f"product {fmt(o['product_seconds_1_thread'], '.3f')} s on 1 thread, "
        f"{fmt(o['product_seconds_2_threads'], '.3f')} s on 2 threads "
        f"({fmt(o['ratio_2_threads'], '.0f')}x).",
        f"ns per removal, largest / smallest: {results['ns_per_removal_spread']:.2f}.",
        f"One stage at 85,320 cubes (S=40, half built, 2 threads): "
        f"{fmt(s['latency_seconds_half_built_2_threads'], '.3f')} s; from the empty state the whole "
        f"`plan` command takes {s['plan_command_wall_seconds_empty_state']:.2f} s with a peak RSS of "
        f"{s['peak_rss_mib']:.1f} MiB.",
        f"One on-line assembly of the 8,000-cube sponge: {results['sponge_8000_assembly']['wall_seconds']:.1f} s "
        f"({results['sponge_8000_assembly']['stages']} stages).",
    ]
    table = "\n".join(lines) + "\n"
    with open(os.path.join(a.out, "results.md"), "w") as f:
        f.write(table)
    sys.stdout.write("\n" + table)
    sys.stdout.write(f"\nwritten: {a.out}/results.json, results.csv, results.md\n")


if __name__ == "__main__":
    main()
