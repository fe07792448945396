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
"""
import sys
from pathlib import Path


def table(page, header):
    """The rows (dicts by header cell) of the first table in page whose header starts so."""
    lines = Path(page).read_text().splitlines()
    for i, line in enumerate(lines):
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
    shapes = table(page, "| rates | shape |")
    good = ["experimental", "case1", "case2"]
    cal = [float(pooled[r]["calibrated in 95 %"]) for r in good]
    paper = [float(pooled[r]["paper in 95 %"]) for r in good]
    print(f"calibrated={percent(min(cal))}-{percent(max(cal))} %")
    print(f"paper={percent(min(paper))}-{percent(max(paper))} %")
    print(f"runs={pooled['experimental']['runs']} runs per rate set")
    c3 = pooled["case3"]
    print(f"case3={percent(c3['calibrated in 95 %'])} % against {percent(c3['paper in 95 %'])} %")
    worse = [r["shape"] for r in shapes if r["rates"] == "case3"
             and float(r["calibrated in 95 %"]) < float(r["paper in 95 %"])]
    print("case3_worse=" + " and ".join(f"the {w}" for w in worse))
    lower = [r for r in pooled if float(pooled[r]["calibrated MRE"]) < float(pooled[r]["paper MRE"])]
    higher = [r for r in pooled if r not in lower]
    print(f"mre_lower=lower than the paper's with {rate_names(lower)}")
    print(f"mre_higher=higher with {rate_names(higher)}")


WORDS = {2: "twice", 3: "three times", 4: "four times", 5: "five times"}
NUMBERS = {5: "five", 6: "six", 7: "seven", 8: "eight", 9: "nine", 10: "ten"}


def fluidic_study():
    page = "docs/fluidic.md"
    models = {r["model"]: r for r in table(page, "| model | total time, s |")}
    physics = models["physics (fluidic, quickest)"]
    tank = models["Gillespie, tank's rates"]
    print(f"insitu=ratio {models['Gillespie, in-situ rates']['physics / this']}")
    print(f"physics={physics['total time, s'].split(' ±')[0]} s both")
    print(f"insitu_total={models['Gillespie, in-situ rates']['total time, s'].split(' ±')[0]} s both")
    too_long = round(1 / float(tank["physics / this"]))
    print(f"too_long={WORDS.get(too_long, f'{too_long} times')} too long")
    print(f"tank={tank['total time, s']} s against {physics['total time, s']} s")
    print(f"physics_over=physics / Gillespie {tank['physics / this']}")
    settings = models["Gillespie, tank's rates with fluidic's settings"]
    print(f"settings={settings['physics / this']} with the trials")
    insitu = {r["k"]: r for r in table(page, "| k | in situ (fluidic), s |")}
    mean = {k: r["in situ (fluidic), s"].split(" ±")[0] for k, r in insitu.items()}
    print(f"k3=({mean['3']} s at k = 3")
    print(f"k2={mean['2']} s at k = 2)")
    tank_k = {k: float(r["tank, s"].split(" ±")[0]) for k, r in insitu.items()}
    print(f"trials=the trials' {min(tank_k['2'], tank_k['3']):.0f} to "
          f"{max(tank_k['2'], tank_k['3']):.0f} s")
    print(f"k1=k = 1 is {float(insitu['1']['in situ / tank']):.1f} of the trials' "
          f"{tank_k['1']:.0f} s")
    heuristics = {r["heuristic"]: r for r in table(page, "| heuristic | total time, s |")}
    print(f"quickest_most={heuristics['quickest']['total time, s']} and "
          f"{heuristics['most']['total time, s']} s")
    print(f"random={heuristics['random']['total time, s']} s")
    complete = int(heuristics["random"]["complete"])
    print(f"random_complete=its {NUMBERS.get(complete, str(complete))} complete runs")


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


def sponge_sites():
    rows = {int(r["sites N"]): r for r in table("docs/swarm.md", "| sites N | samples S |")}

    def simulated(n):
        return float(rows[n]["simulated s"].replace(",", ""))
    print(f"n16=16 sites take {simulated(16) / simulated(4):.2f} times the time of 4")
    print(f"n64=64 sites {simulated(64) / simulated(4):.2f} times")
    least = min(int(r["most on the lattice"].replace(",", "")) for r in rows.values())
    print(f"lattice=More than {least // 100 * 100} robots")
    print("complete=Every run complete" if all(r["complete"] == "yes" for r in rows.values())
          else "complete=not every run complete")


FIGURES = {"estimator-coverage": estimator_coverage, "fluidic-study": fluidic_study,
           "swarm-scaling": swarm_scaling, "robot-log": robot_log, "sponge-sites": sponge_sites}

if __name__ == "__main__":
    if len(sys.argv) != 2 or sys.argv[1] not in FIGURES:
        print(f"doc_values: usage: doc_values.py {'|'.join(FIGURES)}", file=sys.stderr)
        sys.exit(2)
    FIGURES[sys.argv[1]]()
