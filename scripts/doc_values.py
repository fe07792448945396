#!/usr/bin/env python3
"""Figures that a page's prose quotes from a checked table of the same page, as `name=value`
lines for a check-values marker.

  scripts/doc_values.py FIGURES

The table is read from the page as committed; its own marker checks it against the command that
makes it, so a table re-made from a new run makes the prose stale here. FIGURES:
  estimator-coverage   docs/estimator.md, "What this says" (the coverage tables)
  fluidic-study        docs/fluidic.md, "What the figures say" (the study's tables)
  swarm-scaling        docs/swarm.md, Figures, "Scaling on the hand" (its table)
  robot-log            docs/viewing.md, the bytes of a route (the log-size table)
  sponge-sites         docs/swarm.md, "More sites for 1,000 robots on the sponge" (its table)
  pyramid-sites        docs/swarm.md, "More sites on pyramid:79" (its table)
"""
import sys
from pathlib import Path


def table(page, header, after=None):
    """The rows (dicts by header cell) of the first table in page whose header starts so (the
    first after the first line holding `after`, if given)."""
    lines = Path(page).read_text().splitlines()
    start = 0
    if after is not None:
        start = next((i for i, line in enumerate(lines) if after in line), len(lines))
    for i, line in enumerate(lines[start:], start):
        if line.startswith(header):
            names = [c.strip() for c in line.strip().strip("|").split("|")]
            rows = []
            for row in lines[i + 2:]:
                if not row.startswith("|"):
                    break
                rows.append(dict(zip(names, (c.strip() for c in row.strip().strip("|").split("|")))))
            return rows
    sys.exit(f"doc_values: {page}: no table whose header starts {header!r}")


def percent(x):
    return f"{float(x) * 100:.0f}"


def rate_names(names):
    """experimental, case2 -> 'the experimental rates and case 2'; case1, case3 -> 'cases 1 and 3'."""
    words = ["the experimental rates" if n == "experimental" else n for n in names]
    cases = [n[4:] for n in names if n.startswith("case")]
    if len(cases) == len(names) and len(cases) > 1:
        return "cases " + ", ".join(cases[:-1]) + " and " + cases[-1]
    words = [w if not w.startswith("case") else "case " + w[4:] for w in words]
    return ", ".join(words[:-1]) + " and " + words[-1] if len(words) > 1 else words[0]


def estimator_coverage():
    page = "docs/estimator.md"
    pooled = {r["rates"]: r for r in table(page, "| rates | runs |")}
    shape = {(r["rates"], r["shape"]): r for r in table(page, "| rates | shape |")}

    def pct(cell):
        return f"{float(cell) * 100:.1f} %"

    def label(rates):
        if rates == "experimental":
            return "the experimental rates"
        return rates.replace("case", "case ")
    names = ("experimental", "case1", "case2", "case3")
    print(f"runs=Over {pooled['experimental']['runs']} runs per rate set")
    for rates in names:
        r = pooled[rates]
        print(f"{rates}_calibrated={pct(r['calibrated in 95 %'])} of stages with {label(rates)}")
        print(f"{rates}_paper={pct(r['paper in 95 %'])}")
        print(f"{rates}_runs={r['calibrated runs cov.']}")
        print(f"{rates}_error={r['calibrated MRE']} against {r['paper MRE']}")
    weakest = min(shape, key=lambda k: float(shape[k]["calibrated in 95 %"]))
    print(f"weakest=the {weakest[1]} with {label(weakest[0])} "
          f"({pct(shape[weakest]['calibrated in 95 %'])})")
    # The shapes on which the calibrated error is above the paper's, by rate set.
    worse = []
    for rates in names:
        over = [(s, r) for (rt, s), r in shape.items()
                if rt == rates and float(r["calibrated MRE"]) > float(r["paper MRE"])]
        if over:
            worse.append(
                "on " + " and ".join(f"the {s}" for s, _ in over) + f" with {label(rates)} ("
                + " and ".join(r["calibrated MRE"] for _, r in over) + " against "
                + " and ".join(r["paper MRE"] for _, r in over) + ")")
    print(f"worse={'; '.join(worse) if worse else 'on no shape'}")


WORDS = {2: "twice", 3: "three times", 4: "four times", 5: "five times"}


def fluidic_study():
    page = "docs/fluidic.md"

    def mean(cell):
        return float(cell.split(" ±")[0])
    trials = table(page, "| trials | k = 1, s |")[0]
    print(f"trials_k1=about {mean(trials['k = 1, s']):.0f} s")
    k23 = sorted(mean(trials[f"k = {k}, s"]) for k in (2, 3))
    print(f"trials_k23=in {k23[0]:.0f} to {k23[1]:.0f} s")
    models = {r["model"]: r for r in table(page, "| model | total time, s |")}
    physics = models["physics (fluidic, quickest)"]["total time, s"]
    insitu = models["Gillespie, in-situ rates"]
    tank = models["Gillespie, tank's rates"]
    print(f"insitu=({insitu['total time, s']} s against {physics} s, ratio "
          f"{insitu['physics / this']})")
    too_long = round(1 / float(tank["physics / this"]))
    print(f"too_long={WORDS.get(too_long, f'{too_long} times')}")
    print(f"tank=({tank['total time, s']} s: physics / Gillespie {tank['physics / this']};")
    settings = models["Gillespie, tank's rates with fluidic's settings"]
    print(f"settings={settings['physics / this']} with the trials")
    rows = {r["k"]: r for r in table(page, "| k | in situ (fluidic), s |")}

    def timed(cell):
        return cell.split(" (")[0]
    print(f"insitu_k=({timed(rows['3']['in situ (fluidic), s'])} s at k = 3, "
          f"{timed(rows['2']['in situ (fluidic), s'])} s at k = 2, "
          f"{timed(rows['1']['in situ (fluidic), s'])} s at k = 1)")
    ratios = sorted(float(rows[k]["in situ / tank"]) for k in ("2", "3"))
    print(f"ratio_k23={ratios[0]:.2f} to {ratios[1]:.2f} of the trials' times")
    print(f"ratio_k1={rows['1']['in situ / tank']} at k = 1")
    print(f"alone={timed(rows['3']['in situ, one sink open, s'])} s (k = 3), "
          f"{timed(rows['2']['in situ, one sink open, s'])} s (k = 2) and "
          f"{timed(rows['1']['in situ, one sink open, s'])} s (k = 1)")
    jams = table(page, "| run | cubes built | open sink |")
    seeds = [r["run"].split("seed ")[1] for r in jams]
    print(f"jam_seeds=(seeds {', '.join(seeds[:-1])} and {seeds[-1]})")
    built = sorted(int(r["cubes built"]) for r in jams)
    print(f"jam_cubes=placed {built[0]} to {built[-1]} cubes")
    caught = [r["captured, as built"].split(" of ")[0] for r in jams]
    print(f"jam_caught=in {', '.join(caught[:-1])} and {caught[-1]} of 10")
    medians = [r["captured, as built"].split("median ")[1].split(" s")[0] for r in jams]
    print(f"jam_medians=(medians {', '.join(medians[:-1])} and {medians[-1]} s")
    opened = sorted(float(r["captured, without that cube"].split("median ")[1].split(" s")[0])
                    for r in jams)
    print(f"jam_open=(medians {opened[0]:.1f} to {opened[-1]:.1f} s)")
    heuristics = {r["heuristic"]: r for r in table(page, "| heuristic | total time, s |")}
    print(f"quickest=({heuristics['quickest']['total time, s']} s, "
          f"{heuristics['quickest']['complete']} of 20 complete)")
    print(f"most=({heuristics['most']['total time, s']} s)")
    print(f"random={heuristics['random']['total time, s']} s)")


def swarm_scaling():
    page = "docs/swarm.md"
    rows = table(page, "| robots | controller | runs complete | mean completion time (s), 95 % CI "
                 "| most on")

    def number(cell):
        return float(cell.split(" ±")[0].replace(",", ""))
    for controller in ("waiting", "nearest"):
        mine = {int(r["robots"]): r for r in rows if r["controller"] == controller}
        best = min(mine, key=lambda n: number(mine[n]["mean completion time (s), 95 % CI"]))
        t = number(mine[best]["mean completion time (s), 95 % CI"])
        print(f"{controller}_best={best} robots ({t:,.0f} s)")
        beyond = [n for n in sorted(mine) if n > best]
        ratios = [f"{number(mine[n]['mean completion time (s), 95 % CI']) / t:.2f}"
                  for n in beyond]
        counts = [f"{n:,}" for n in beyond]
        joined = ", ".join(ratios[:-1]) + " and " + ratios[-1] if len(ratios) > 1 else ratios[0]
        names = ", ".join(counts[:-1]) + " and " + counts[-1] if len(counts) > 1 else counts[0]
        print(f"{controller}_beyond={names} robots")
        print(f"{controller}_ratios=take {joined} times as long")
        most = max(float(mine[n]["most on the lattice (mean)"].replace(",", "")) for n in beyond)
        if controller == "waiting":
            print(f"waiting_lattice=fewer than {(int(most) // 10 + 1) * 10} are on the lattice")
        else:
            print(f"nearest_lattice=all {most:,.0f} on the lattice")


def robot_log():
    rows = table("docs/viewing.md", "| robots | events.lcm |")
    count = size = 0
    for r in rows:
        n, mb = r["robot routes"].split(" (")
        count += int(n.replace(",", ""))
        size += float(mb.split()[0]) * 1e6
    print(f"route=about {round(size / count, -2):.0f} bytes")


def joined(items):
    """a, b and c."""
    return ", ".join(items[:-1]) + " and " + items[-1] if len(items) > 1 else items[0]


def pyramid_sites():
    rows = table("docs/swarm.md", "| robots | sites N | samples S | re-plan window, s |",
                 after="**More sites on `pyramid:79`**")
    counts = sorted({r["robots"] for r in rows}, key=lambda r: int(r.replace(",", "")))
    for robots in counts:
        mine = sorted((r for r in rows if r["robots"] == robots), key=lambda r: int(r["sites N"]))
        key = robots.replace(",", "")
        print(f"cubes_{key}={robots} robots build {joined([r['cubes'] for r in mine])} cubes")
        best = min(mine, key=lambda r: float(r["s per cube"]))
        print(f"best_{key}=fastest with {best['sites N']} sites ({best['s per cube']} s per cube)")
    print(f"sites={joined(sorted({r['sites N'] for r in rows}, key=int))}")
    dead = sum(int(r["dead states"]) + int(r["invalid placements"]) for r in rows)
    print(f"clean={dead} dead states or invalid placements")


def sponge_sites():
    rows = {(int(r["sites N"]), float(r["re-plan window, s"])): r
            for r in table("docs/swarm.md", "| robots | sites N | samples S | re-plan window, s |")}

    def number(n, w, column):
        return float(rows[n, w][column].replace(",", ""))
    print(f"n16=16 sites take {number(16, 0, 'simulated s') / number(4, 0, 'simulated s'):.2f} "
          "times the time of 4")
    print(f"n64=64 sites {number(64, 0, 'simulated s') / number(4, 0, 'simulated s'):.2f} times")
    least = min(int(r["most on the lattice"].replace(",", "")) for r in rows.values())
    print(f"lattice=More than {least // 100 * 100} robots")
    print("complete=Every run complete" if all(r["complete"] == "yes" for r in rows.values())
          else "complete=not every run complete")
    print("safe=0 dead states, 0 invalid placements"
          if all(r["dead states"] == "0" and r["invalid placements"] == "0" for r in rows.values())
          else "safe=dead states or invalid placements")
    plans = [number(n, 2, "plans") for n in (4, 16, 64, 256)]
    print(f"plans=from about {round(number(4, 0, 'plans'), -3):,.0f} to about "
          f"{round(sum(plans) / len(plans), -3):,.0f}")
    ratios = [f"{number(n, 2, 'simulated s') / number(n, 0, 'simulated s'):.2f}" for n in (4, 16, 64)]
    print(f"window_time={', '.join(ratios[:-1])} and {ratios[-1]} times")
    print(f"n256=N = 256 (S = 2,560) completes in {number(256, 2, 'simulated s'):,.1f} s")


FIGURES = {"estimator-coverage": estimator_coverage, "fluidic-study": fluidic_study,
           "swarm-scaling": swarm_scaling, "robot-log": robot_log, "sponge-sites": sponge_sites,
           "pyramid-sites": pyramid_sites}

if __name__ == "__main__":
    if len(sys.argv) != 2 or sys.argv[1] not in FIGURES:
        print(f"doc_values: usage: doc_values.py {'|'.join(FIGURES)}", file=sys.stderr)
        sys.exit(2)
    FIGURES[sys.argv[1]]()
