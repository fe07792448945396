#!/usr/bin/env python3
"""Site-safety studies (issue: safe promotion under asynchrony).

  price:  the paper's sequential arrival model (`swarmbuild assemble`) on the built-in shapes,
          with --site-safety joint and none, over seeds: time per cube and sites per stage.
  stress: the asynchronous model (`swarmbuild async`) with many robots, high delay and loss,
          over seeds: every run must end without a dead state (a non-zero count fails it).

Writes OUT/price.{csv,md} and OUT/stress.{csv,md}; prints the tables.
"""
import argparse
import csv
import itertools
import json
import statistics
import subprocess
import sys
from pathlib import Path


def run(binary, args, out):
    cmd = [binary] + args + ["--out", str(out), "--quiet"]
    proc = subprocess.run(cmd, capture_output=True, text=True)
    if proc.returncode not in (0, 3):
        sys.exit(f"failed ({proc.returncode}): {' '.join(cmd)}\n{proc.stderr}")
    return json.loads((out / "summary.json").read_text())


def table(rows, columns):
    lines = ["| " + " | ".join(columns) + " |", "|" + "---|" * len(columns)]
    for r in rows:
        lines.append("| " + " | ".join(str(r[c]) for c in columns) + " |")
    return "\n".join(lines)


def write(out, name, rows, columns):
    with open(out / f"{name}.csv", "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=columns)
        w.writeheader()
        w.writerows(rows)
    md = table(rows, columns)
    (out / f"{name}.md").write_text(md + "\n")
    print(md)


def price(binary, out, shapes, seeds):
    rows = []
    for shape in shapes:
        per = {}
        for safety in ("none", "joint"):
            res = [run(binary, ["assemble", "--shape", shape, "--site-safety", safety,
                                "--seed", str(s)], out / "runs" / f"{shape}-{safety}-{s}")
                   for s in seeds]
            per[safety] = res
        n, j = per["none"], per["joint"]
        tn = statistics.mean(r["time_per_cube"] for r in n)
        tj = statistics.mean(r["time_per_cube"] for r in j)
        rows.append({
            "shape": shape, "cubes": n[0]["cubes"], "seeds": len(seeds),
            "s_per_cube_none": f"{tn:.3f}", "s_per_cube_joint": f"{tj:.3f}",
            "loss_percent": f"{100 * (tj - tn) / tn:+.1f}",
            "sites_per_stage_none": f"{statistics.mean(r['mean_sites_per_stage'] for r in n):.2f}",
            "sites_per_stage_joint": f"{statistics.mean(r['mean_sites_per_stage'] for r in j):.2f}",
            "complete_joint": sum(r["complete"] for r in j),
        })
    write(out, "price", rows, list(rows[0].keys()))


def stress(binary, out, shapes, robots, delays, losses, seeds, safety):
    rows, dead_total = [], 0
    for shape, r, d, l in itertools.product(shapes, robots, delays, losses):
        res = [run(binary, ["async", "--shape", shape, "--robots", str(r), "--message-delay",
                            str(d), "--message-loss", str(l), "--duplication", "0.1",
                            "--robot-failure-rate", "0.5", "--site-safety", safety,
                            "--seed", str(s)],
                   out / "runs" / f"async-{shape}-{r}-{d}-{l}-{s}")
               for s in seeds]
        dead = sum(x["dead_states"] for x in res)
        dead_total += dead
        rows.append({
            "shape": shape, "robots": r, "delay_s": d, "loss": l, "seeds": len(seeds),
            "complete": sum(x["complete"] for x in res), "dead_states": dead,
            "illegal": sum(x["invalid_placements"] for x in res),
            "mean_s_per_cube": f"{statistics.mean(x['time_per_cube'] for x in res):.3f}",
            "mean_outstanding_max": f"{statistics.mean(x['max_outstanding'] for x in res):.1f}",
            "messages_lost": sum(x["messages_lost"] for x in res),
            "wall_s": f"{sum(x['wall_seconds'] for x in res):.1f}",
        })
    write(out, f"stress-{safety}", rows, list(rows[0].keys()))
    return dead_total


def main():
    p = argparse.ArgumentParser(description=__doc__,
                                formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("study", choices=["price", "stress", "all"])
    p.add_argument("--binary", default="build/bin/swarmbuild")
    p.add_argument("--out", default="out/site-safety")
    p.add_argument("--seeds", type=int, default=5)
    p.add_argument("--shapes", default="hand,eiffel,arch,cantilever,shell,vault,protrusions,wall")
    p.add_argument("--stress-shapes", default="wall,arch,hand")
    p.add_argument("--robots", default="10,100,1000")
    p.add_argument("--delays", default="0.5,5,30")
    p.add_argument("--losses", default="0,0.3,0.6")
    p.add_argument("--safety", default="joint", choices=["joint", "none"],
                   help="stress: the switch under test (none shows the failure it prevents)")
    a = p.parse_args()
    out = Path(a.out)
    out.mkdir(parents=True, exist_ok=True)
    seeds = list(range(1, a.seeds + 1))
    if a.study in ("price", "all"):
        price(a.binary, out, a.shapes.split(","), seeds)
    if a.study in ("stress", "all"):
        dead = stress(a.binary, out, a.stress_shapes.split(","),
                      [int(x) for x in a.robots.split(",")],
                      [float(x) for x in a.delays.split(",")],
                      [float(x) for x in a.losses.split(",")], seeds, a.safety)
        print(f"dead states in all stress runs: {dead}")
        if dead and a.safety == "joint":
            sys.exit(1)


if __name__ == "__main__":
    main()
