"""The fluidic study (docs/fluidic.md): is the paper's arrival model right for a tank?

1. Fig. 8 in simulation: `swarmbuild tank --trials T` (the paper's trials), and the same trials
   with the physics settings of `fluidic` (2 flow points per cm, 2 sub-steps, no continuous
   collision), so that a difference in (2) is not the settings'.
2. The assumption tested: (a) in-situ attraction times by k, pooled over whole assemblies
   (`fluidic`, seeds 1..SEEDS), against the tank's; (b) whole-assembly time by physics against
   `assemble` (Gillespie) on the same planar shape with the tank's rates (the same N, S, seeds),
   and against `assemble` with the in-situ rates; means with 95 % t intervals. The in-situ
   times are also measured with one sink open at a time (N = 1), where no sinks compete.
3. The heuristics quickest, random and most under physics on the same shape.
4. The jams: every fluidic run of (2) and (3) that stopped at --max-time, its open sinks at the
   end (from its log, through `swarmbuild export`), and for each sink that has a cube diagonally
   across its open corner, how often a fresh tank with that structure captures at it
   (`fluidic --assembled` the run's cubes, the sink the one cell left, N = 1, seeds
   1..--probe-seeds, --probe-time simulated seconds each), with that cube and without it.

Writes OUT/study.md and the same tables into docs/fluidic.md between the study's markers.
"""
import csv
import json
import os
import shutil
import statistics
import subprocess
import sys
import tempfile

from study_common import interval, markdown_table, parser

FLUIDIC_PHYSICS = ["--flow-resolution", "2", "--substeps", "2", "--continuous=false"]
BEGIN = "<!-- fluidic-study:begin -->"
END = "<!-- fluidic-study:end -->"


def run(args, out):
    """Runs the binary with `args` into `out` (cleared) and returns its summary.json."""
    if args[0] == "tank":  # it has no --force: its directory is cleared here
        shutil.rmtree(out, ignore_errors=True)
        cmd = [ARGS.binary] + args + ["-q", "--out", out]
    else:
        cmd = [ARGS.binary] + args + ["-q", "--force", "--out", out]
    done = subprocess.run(cmd, capture_output=True, text=True)
    if done.returncode != 0:
        sys.exit(f"fluidic_study: {' '.join(cmd)} exited {done.returncode}: {done.stderr.strip()}")
    with open(os.path.join(out, "summary.json")) as f:
        return json.load(f)


def tank(name, extra):
    out = os.path.join(ARGS.out, name)
    s = run(["tank", "--trials", str(ARGS.trials), "--seed", "1"] + extra, out)
    return s, os.path.join(out, "rates.json")


def ci(values, digits=1):
    mean, half = interval(values)
    return f"{mean:.{digits}f} ± {half:.{digits}f}"


def final_sinks(run_dir):
    """The sinks open when `run_dir`'s run stopped: its last site set, as (x, y, k)."""
    with tempfile.TemporaryDirectory() as tables:
        cmd = [ARGS.binary, "export", run_dir, "--out", tables]
        done = subprocess.run(cmd, capture_output=True, text=True)
        if done.returncode != 0:
            sys.exit(f"fluidic_study: {' '.join(cmd)} exited {done.returncode}: "
                     f"{done.stderr.strip()}")
        with open(os.path.join(tables, "sites.sites.csv"), newline="") as f:
            rows = list(csv.DictReader(f))
    last = max(int(r["message"]) for r in rows)
    return [(int(r["x"]), int(r["y"]), int(r["configuration"])) for r in rows
            if int(r["message"]) == last]


def occluders(x, y, built):
    """The cubes diagonal to cell (x, y) whose two cells beside it, next to the cell, are free:
    cubes across the open corner of a sink, which k (face neighbours only) does not see."""
    return [(a, b) for a in (x - 1, x + 1) for b in (y - 1, y + 1)
            if (a, b) in built and (a, y) not in built and (x, b) not in built]


def probe(name, built, sink):
    """Fresh tanks with `built` and one sink at `sink`: (captured, median time of those) over
    the probe seeds."""
    folder = os.path.join(ARGS.out, "jam-probes", name)
    os.makedirs(folder, exist_ok=True)
    assembled, target = os.path.join(folder, "built.xyz"), os.path.join(folder, "target.xyz")
    with open(assembled, "w") as f:
        f.writelines(f"{x} {y} 0\n" for x, y in sorted(built))
    with open(target, "w") as f:
        f.writelines(f"{x} {y} 0\n" for x, y in sorted(built | {sink}))
    times = []
    for k in range(1, ARGS.probe_seeds + 1):
        s = run(["fluidic", "--shape", target, "--assembled", assembled, "--sites", "1",
                 "--seed", str(k), "--max-time", str(ARGS.probe_time)],
                os.path.join(folder, str(k)))
        if s["complete"]:
            times.append(s["total_time"])
    median = f", median {statistics.median(times):.1f} s" if times else ""
    return f"{len(times)} of {ARGS.probe_seeds}{median}"


def jams(physics):
    """Section (4)'s rows: one per open sink of each run that stopped at the time limit."""
    rows = []
    for h, runs in physics.items():
        for seed, s in enumerate(runs, start=1):
            if s["complete"]:
                continue
            run_dir = os.path.join(ARGS.out, f"fluidic-{h}", str(seed))
            with open(os.path.join(run_dir, "placements.csv"), newline="") as f:
                built = {(int(r["x"]), int(r["y"])) for r in csv.DictReader(f)}
            for x, y, k in final_sinks(run_dir):
                across = occluders(x, y, built)
                row = {"run": f"{h}, seed {seed}", "cubes built": s["placed"],
                       "open sink": f"({x}, {y}), k = {k}",
                       "cube across its open corner": ", ".join(f"({a}, {b})" for a, b in across)
                       or "none"}
                name = f"{h}-{seed}-{x}-{y}"
                row["captured, as built"] = probe(name, built, (x, y))
                row["captured, without that cube"] = (
                    probe(name + "-open", built - set(across), (x, y)) if across else "")
                rows.append(row)
    return rows


def main():
    os.makedirs(ARGS.out, exist_ok=True)
    seeds = range(1, ARGS.seeds + 1)
    planning = ["--shape", ARGS.shape, "--samples", str(ARGS.samples), "--sites", str(ARGS.sites)]

    # (1) Fig. 8 in simulation.
    paper_tank, paper_rates = tank("tank", [])
    fluidic_tank, fluidic_rates = tank("tank-fluidic-physics", FLUIDIC_PHYSICS)
    rows1 = []
    for s, label in ((paper_tank, "tank defaults"), (fluidic_tank, "fluidic's physics settings")):
        row = {"trials": label}
        for c in s["configurations"]:
            row[f"k = {c['configuration']}, s"] = f"{c['mean']:.2f} ± {c['standard_error']:.2f}"
        rows1.append(row)

    # (2) and (3): fluidic under each heuristic; assemble under the tank's rates.
    physics = {}
    for h in ("quickest", "random", "most"):
        physics[h] = [run(["fluidic"] + planning + ["--heuristic", h, "--seed", str(k),
                                                    "--max-time", str(ARGS.max_time)],
                          os.path.join(ARGS.out, f"fluidic-{h}", str(k))) for k in seeds]
    quick = physics["quickest"]
    # The same with one sink open at a time: no sinks compete for the modules.
    alone = [run(["fluidic"] + planning[:-1] + ["1", "--heuristic", "quickest", "--seed", str(k),
                                                "--max-time", str(ARGS.max_time)],
                 os.path.join(ARGS.out, "fluidic-quickest-one-sink", str(k))) for k in seeds]

    def pool(runs):
        """In-situ attraction pooled over `runs`: (captures, exposure) per k."""
        return {k: (sum(s["in_situ_attraction"][k]["events"] for s in runs),
                    sum(s["in_situ_attraction"][k]["exposure"] for s in runs))
                for k in ("k1", "k2", "k3")}

    def pooled_mean(events, exposure):
        """Mean attraction time ± its standard error (exposure / captures), with the count."""
        if not events:
            return "no capture"
        mean = exposure / events
        return f"{mean:.2f} ± {mean / events ** 0.5:.2f} ({events} captures)"

    pooled, pooled_alone = pool(quick), pool(alone)
    insitu_rates = os.path.join(ARGS.out, "in_situ_rates.json")
    with open(insitu_rates, "w") as f:
        json.dump({f"E{i + 1}": (pooled[k][1] / pooled[k][0] if pooled[k][0] else 1e9)
                   for i, k in enumerate(("k1", "k2", "k3"))} | {"source": "fluidic in situ"}, f)
    rows2a = []
    for i, k in enumerate(("k1", "k2", "k3")):
        events, exposure = pooled[k]
        mean = exposure / events if events else float("nan")
        row = {"k": i + 1, "in situ (fluidic), s": pooled_mean(events, exposure),
               "in situ, one sink open, s": pooled_mean(*pooled_alone[k])}
        for s, label in ((paper_tank, "tank, s"), (fluidic_tank, "tank, fluidic settings, s")):
            c = s["configurations"][i]
            row[label] = f"{c['mean']:.2f} ± {c['standard_error']:.2f}"
            row[f"in situ / {label[:-3]}"] = f"{mean / c['mean']:.2f}"
        rows2a.append(row)

    gillespie = {}
    for name, rates in (("tank", paper_rates), ("tank-fluidic-physics", fluidic_rates),
                        ("in-situ", insitu_rates)):
        gillespie[name] = [
            run(["assemble", "--world", "planar", "--rates", rates, "--seed", str(k)] + planning,
                os.path.join(ARGS.out, f"assemble-{name}", str(k))) for k in seeds]
    phys_t = [s["total_time"] for s in quick]
    rows2b = [{"model": "physics (fluidic, quickest)", "total time, s": ci(phys_t),
               "complete": sum(s["complete"] for s in quick)}]
    for name, label in (("tank", "Gillespie, tank's rates"),
                        ("tank-fluidic-physics", "Gillespie, tank's rates with fluidic's settings"),
                        ("in-situ", "Gillespie, in-situ rates")):
        t = [s["total_time"] for s in gillespie[name]]
        rows2b.append({"model": label, "total time, s": ci(t),
                       "complete": sum(s["complete"] for s in gillespie[name]),
                       "physics / this": f"{sum(phys_t) / sum(t):.2f}"})

    rows3 = []
    for h, runs in physics.items():
        rows3.append({"heuristic": h, "total time, s": ci([s["total_time"] for s in runs]),
                      "time per cube, s": ci([s["time_per_cube"] for s in runs], 2),
                      "complete": sum(s["complete"] for s in runs),
                      "illegal captures": sum(s["illegal_captures"] for s in runs),
                      "speed-up (wall)": f"{sum(s['total_time'] for s in runs) / sum(s['wall_seconds'] for s in runs):.0f}"})

    rows4 = jams(physics)

    cmd = (f"scripts/fluidic_study.sh --shape {ARGS.shape} --seeds {ARGS.seeds} "
           f"--trials {ARGS.trials} --samples {ARGS.samples} --sites {ARGS.sites} "
           f"--max-time {ARGS.max_time:g} --probe-seeds {ARGS.probe_seeds} "
           f"--probe-time {ARGS.probe_time:g}")
    args = cmd.split(" ", 1)[1]
    text = "\n".join([
        BEGIN,
        # scripts/check_docs.sh --all reruns the study into a copy of the page and compares them.
        f"<!-- check-file-slow: cp docs/fluidic.md {{out}} && /usr/bin/python3 "
        f"scripts/fluidic_study.py {args} --doc {{out}} >/dev/null -->",
        f"Made by `{cmd}` (seeds 1 to {ARGS.seeds}; tank trials seed 1). Means ± standard error "
        "for attraction times; means ± 95 % t half-width over seeds for whole assemblies. A "
        f"fluidic run still incomplete at {ARGS.max_time:g} simulated seconds stops there and "
        "counts with that time (a lower bound), and not in `complete`.",
        "",
        "(1) Fig. 8 in simulation, mean attraction time by configuration:",
        "",
        markdown_table(rows1, list(rows1[0].keys())),
        "",
        f"(2a) In-situ attraction times during whole assemblies of `{ARGS.shape}` (quickest, "
        f"{ARGS.sites} sinks, 20 modules; exposure / captures pooled over seeds; and the same "
        "with one sink open at a time, so that no sinks compete for the modules) against the "
        "tank's:",
        "",
        markdown_table(rows2a, list(rows2a[0].keys())),
        "",
        f"(2b) Whole-assembly time of `{ARGS.shape}` (S = {ARGS.samples}, N = {ARGS.sites}), "
        "physics against the paper's model:",
        "",
        markdown_table(rows2b, ["model", "total time, s", "complete", "physics / this"]),
        "",
        "(3) Heuristics under physics:",
        "",
        markdown_table(rows3, list(rows3[0].keys())),
        "",
        f"(4) The jams: the open sinks of every run above that stopped at {ARGS.max_time:g} s, "
        "and how often a fresh tank with the run's cubes captures at that sink alone "
        f"(`fluidic --assembled`, N = 1, seeds 1 to {ARGS.probe_seeds}, "
        f"{ARGS.probe_time:g} simulated seconds each), with the cube across its open corner and "
        "without it:",
        "",
        markdown_table(rows4, list(rows4[0].keys())) if rows4 else "No run stopped there.",
        END,
    ])
    with open(os.path.join(ARGS.out, "study.md"), "w") as f:
        f.write(text + "\n")
    doc = ARGS.doc
    if doc:
        with open(doc) as f:
            old = f.read()
        if BEGIN in old and END in old:
            new = old[:old.index(BEGIN)] + text + old[old.index(END) + len(END):]
        else:
            new = old.rstrip("\n") + "\n\n" + text + "\n"
        with open(doc, "w") as f:
            f.write(new)
    print(text)


if __name__ == "__main__":
    p = parser(__doc__, shape="disk", seeds=20, out="out/fluidic-study")
    p.add_argument("--trials", type=int, default=50, help="tank trials per configuration")
    p.add_argument("--max-time", type=float, default=1000,
                   help="simulated seconds after which a fluidic run stops incomplete")
    p.add_argument("--samples", type=int, default=40)
    p.add_argument("--sites", type=int, default=4)
    p.add_argument("--probe-seeds", type=int, default=10,
                   help="fresh tanks per open sink of a jammed run (section 4)")
    p.add_argument("--probe-time", type=float, default=300,
                   help="simulated seconds each of those tanks runs at most")
    p.add_argument("--doc", default="docs/fluidic.md", help="'' writes only OUT/study.md")
    ARGS = p.parse_args()
    main()
