#!/usr/bin/env python3
"""The paper's section 6 reproduced: runs experiments/paper/*.yaml through the sweep
(scripts/sweep.sh) and writes docs/paper-results.md, each claim with the paper's words, our
figure with 95 % intervals and a verdict from a statistical test.

    reproduce.py [--out DIR] [--doc FILE] [--runs-scale F] [--jobs J] [--only NAMES] [--tiny]

--runs-scale F multiplies every experiment's seed count (at least 2 runs per condition are
kept); the default 1 is the paper's counts. "F,PART=G,..." gives some parts (or single experiment
files, by name) their own factor, e.g. --runs-scale 0.1,fig9b=0.2,fig9b-tank=0.05. --only runs and reports only the named parts
(fig9b, fig9c, fig10, fig11a, fig11bc, fig12, scaling). --tiny is the ctest version: 2 runs
per condition, the small wall in place of the hand, fewer grid values, into DIR/paper-results.md.
Every figure in the document is read from the sweeps' files under DIR; the document names the
command and the run counts that made it.
"""
import argparse
import json
import math
import shlex
import subprocess
import sys
import time
from datetime import datetime
from pathlib import Path

import numpy as np
import pandas as pd
import yaml
from scipy import stats

ROOT = Path(__file__).resolve().parents[2]
EXPERIMENTS = ROOT / "experiments" / "paper"
PAPER = Path("/work/shared/paper/001_dab9405c3f10cbb2.txt")
PARTS = ("fig9b", "fig9c", "fig10", "fig11a", "fig11bc", "fig12", "scaling")
ALPHA = 0.05
SCALING_SIZES = (5, 11, 23, 39, 55, 79)  # pyramid:K, up to 85,320 cubes
TINY_SCALING_SIZES = (5, 11)

# The paper's words, quoted from its text (our copy of the IJRR article).
QUOTES = {
    "fig9b": "We found no statistical decrease in the assembly times for the heuristics as "
             "compared to the random baseline.",
    "fig9c": "In all three cases, the *Quickest Paths* heuristic was found to lead to the fastest "
             "assembly times (or at least be tied with one of the other two heuristics for fastest "
             "assembly times). Conversely, the *Most Paths* heuristic actually increased assembly "
             "times in two cases with respect to random selection.",
    "fig10": "For each of the new shapes, the average assembly time for the *Quickest Paths* "
             "heuristic was significantly shorter than for either the *Most Paths* or *Random* "
             "alternatives. In addition, in each case, the *Most Paths* heuristic's average "
             "assembly time was longer than random, except for the *Eiffel* shape, which was not "
             "significantly different.",
    "fig11a": "for the test case, the average assembly time per cube decreased as the number of "
              "samples increased from 10 to 40, even with random location selection.",
    "fig11a-exp": "The experimental assembly rates showed no change.",
    "fig11a-beyond": "this effect diminished as the number of samples increased from 40 to 60",
    "fig11b": "As expected, the average assembly time per cube decreases as the allowed number of "
              "parallel sites increases.",
    "fig11b-dim": "However, we see diminishing returns as the number of promotion sites "
                  "increases.",
    "fig11c": "as the number of promotion sites increases from two up to 10, this reduction "
              "decreases from 20% down to 5%.",
    "fig11c-cap": "Beyond four sites, the reduction in assembly time due to the *Quickest Paths* "
                  "heuristic remained relatively constant at approximately 7%.",
    "fig12": "For this particular run, we see that the simulated assembly time falls within these "
             "bounds for the majority of the assembly.",
    "fig12-eval": "We tested our assembly time predictions over the course of 120 runs",
    "scaling": "Finally, we analyze the scaling of the computational effort exerted by our "
               "algorithm with the number of modules in the target structure.",
}


def check_quotes():
    """Every quote must be in the paper's text (whitespace aside), or the script stops."""
    if not PAPER.exists():
        return
    text = " ".join(PAPER.read_text().split())
    for key, q in QUOTES.items():
        if " ".join(q.split()) not in text:
            sys.exit(f"reproduce: the quote {key!r} is not in {PAPER}")


# ----------------------------------------------------------------------------------- running

def experiment_files(part):
    if part == "fig9b":
        return ["fig9b", "fig9b-defaults", "fig9b-tank"]
    if part == "fig11bc":
        return sorted(p.stem for p in EXPERIMENTS.glob("fig11bc-n*.yaml"))
    return [part]


def tiny_edit(name, doc):
    """The ctest version of an experiment: the wall for the hand, fewer grid values."""
    fixed = doc.setdefault("fixed", {})
    if fixed.get("shape") == "hand":
        fixed["shape"] = "wall"
    grid = doc.get("grid") or {}
    if "shape" in grid:
        grid["shape"] = ["wall", "arch"]
    if "samples" in grid:
        grid["samples"] = [10, 40]
    if name.startswith("fig11bc") and name not in ("fig11bc-n02", "fig11bc-n04"):
        return None
    return doc


def parse_scale(text):
    """"F" or "F,PART=G,...": the default factor and each part's own; None if malformed."""
    scales = {}
    try:
        for i, item in enumerate(text.split(",")):
            part, _, value = item.rpartition("=")
            if (i == 0) != (part == ""):
                return None
            if part and part not in PARTS and not (EXPERIMENTS / f"{part}.yaml").exists():
                return None
            scales[part or "*"] = float(value)
    except ValueError:
        return None
    if not all(v > 0 and math.isfinite(v) for v in scales.values()):
        return None
    return scales


def part_of(name):
    return "fig11bc" if name.startswith("fig11bc") else ("fig9b" if name.startswith("fig9b")
                                                        else name)


def prepare(name, a, out, tank_rates):
    """Writes the experiment as run (seeds scaled, the tank's rates file) to OUT/experiments."""
    doc = yaml.safe_load((EXPERIMENTS / f"{name}.yaml").read_text())
    if a.tiny:
        doc = tiny_edit(name, doc)
        if doc is None:
            return None
    scale = a.scales.get(name, a.scales.get(part_of(name), a.scales["*"]))
    seeds = 2 if a.tiny else max(2, int(round(doc["seeds"] * scale)))
    doc["seeds"] = seeds
    if doc["fixed"].get("rates", "").endswith(".json"):
        doc["fixed"]["rates"] = str(tank_rates)
    path = out / "experiments" / f"{name}.yaml"
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(yaml.safe_dump(doc, sort_keys=False))
    return path


def run_sweep(path, out, a):
    sweep_dir = out / "sweeps" / path.stem
    cmd = [str(ROOT / "scripts" / "sweep.sh"), str(path), "--out", str(sweep_dir),
           "--jobs", str(a.jobs), "--binary", a.binary]
    print("reproduce:", " ".join(shlex.quote(c) for c in cmd), flush=True)
    code = subprocess.run(cmd, cwd=ROOT).returncode
    if code not in (0, 1):
        sys.exit(f"reproduce: the sweep of {path} exited {code}")
    runs = pd.read_csv(sweep_dir / "runs.csv")
    return runs, sweep_dir


def run_seconds(sweep_dirs):
    """The runs of the sweeps; their wall times summed (each run's end less its start, from its
    manifest.json); and the time from the first run's start to the last run's end."""
    count, seconds, first, last = 0, 0.0, None, None
    for sweep_dir in sweep_dirs:
        for manifest in sweep_dir.glob("runs/*/seed-*/manifest.json"):
            m = json.loads(manifest.read_text())
            if m.get("start") and m.get("end"):
                start, end = (datetime.fromisoformat(m[k].replace("Z", "+00:00"))
                              for k in ("start", "end"))
                seconds += (end - start).total_seconds()
                count += 1
                first = start if first is None else min(first, start)
                last = end if last is None else max(last, end)
    span = (last - first).total_seconds() if count else 0.0
    return count, seconds, span


def run_tank(out, a):
    trials = 3 if a.tiny else 50
    tank_dir = out / f"tank-{trials}"
    if not (tank_dir / "rates.json").exists():  # the same seed gives the same rates
        cmd = [a.binary, "tank", "--trials", str(trials), "--seed", "1", "--out", str(tank_dir),
               "--quiet"]
        print("reproduce:", " ".join(cmd), flush=True)
        subprocess.run(cmd, check=True, stdout=subprocess.DEVNULL)
    return tank_dir / "rates.json", trials


# ---------------------------------------------------------------------------------- statistics

def ok_values(runs, column="time_per_cube", **where):
    r = runs[runs["status"] == "ok"]
    for k, v in where.items():
        r = r[r[k].astype(str) == str(v)]
    return r[column].astype(float).to_numpy()


def mean_ci(x):
    x = np.asarray(x, float)
    n = len(x)
    m = float(np.mean(x)) if n else float("nan")
    if n < 2:
        return m, float("nan"), float("nan")
    h = stats.t.ppf(0.975, n - 1) * np.std(x, ddof=1) / math.sqrt(n)
    return m, m - h, m + h


def fmt_ci(x, digits=3):
    m, lo, hi = mean_ci(x)
    return f"{m:.{digits}f} [{lo:.{digits}f}, {hi:.{digits}f}]"


def welch(x, y, alternative="two-sided"):
    """Welch's t test p value (SciPy); nan when either side has fewer than 2 runs."""
    if len(x) < 2 or len(y) < 2:
        return float("nan")
    return float(stats.ttest_ind(x, y, equal_var=False, alternative=alternative).pvalue)


def fmt_p(p):
    return "n/a" if math.isnan(p) else (f"{p:.2g}" if p >= 1e-4 else f"{p:.1e}")


def verdict(ok):
    return "**agrees**" if ok else "**differs**"


def reduction_ci(q, r, seed=1, resamples=2000):
    """1 - mean(q) / mean(r) with a 95 % percentile bootstrap interval (fixed seed)."""
    rng = np.random.default_rng(seed)
    point = 1 - np.mean(q) / np.mean(r)
    if len(q) < 2 or len(r) < 2:
        return point, float("nan"), float("nan")
    boots = [1 - np.mean(rng.choice(q, len(q))) / np.mean(rng.choice(r, len(r)))
             for _ in range(resamples)]
    return point, float(np.percentile(boots, 2.5)), float(np.percentile(boots, 97.5))


# ------------------------------------------------------------------------------------ the parts

class Doc:
    def __init__(self):
        self.lines = []
        self.section = ""
        self.verdicts = []  # (section, claim, agrees), for the summary at the top

    def __call__(self, *lines):
        self.lines.extend(lines)
        for line in lines:
            if line.startswith("## "):
                self.section = line[3:]

    def verdict(self, ok, claim):
        """verdict(ok), and the claim kept for the page's summary under this section."""
        self.verdicts.append((self.section, claim, bool(ok)))
        return verdict(ok)

    def table(self, header, rows):
        self("| " + " | ".join(header) + " |", "|" + "---|" * len(header))
        for r in rows:
            self("| " + " | ".join(str(c) for c in r) + " |")
        self("")


def counts_text(runs):
    n_ok = int((runs["status"] == "ok").sum())
    per = runs.groupby("condition").size()
    return f"{len(runs)} runs ({n_ok} ok), {int(per.min())} per condition"


HEURISTICS = ("quickest", "most", "random")


def heuristic_table(doc, runs, where=None):
    where = where or {}
    rows = []
    for h in HEURISTICS:
        x = ok_values(runs, heuristic=h, **where)
        if len(x):
            rows.append([h, len(x), fmt_ci(x)])
    doc.table(["heuristic", "runs", "time per cube, s: mean [95 % t interval]"], rows)


def expected_seconds(runs):
    """E1, E2, E3 of the runs' rates (summary.json's rates.E1-E3), or None without a run."""
    ok = runs[runs["status"] == "ok"]
    return None if ok.empty else [float(ok[f"rates.E{k}"].iloc[0]) for k in (1, 2, 3)]


def part_fig9b(doc, res, cmdline):
    doc("## Fig. 9(b): the heuristics with the experimental rates", "",
        f"> {QUOTES['fig9b']}", "")
    for name, label in (("fig9b", "the paper's preset (`--preset paper`), experimental "
                                  "placeholder rates"),
                        ("fig9b-defaults", "our defaults (joint site safety, reachable sites), "
                                           "experimental placeholder rates"),
                        ("fig9b-tank", "the paper's preset, the rates the Box2D tank measured")):
        runs, _ = res[name]
        doc(f"**{label}** (`experiments/paper/{name}.yaml`, {counts_text(runs)}):", "")
        if name == "fig9b-tank":
            doc(f"Rates: {res['tank_rates_text']}.", "")
        heuristic_table(doc, runs)
        r = ok_values(runs, heuristic="random")
        ps = {h: welch(ok_values(runs, heuristic=h), r, "less") for h in ("quickest", "most")}
        faster = [h for h, p in ps.items() if p < ALPHA]
        finding = (f"A significant decrease at 5 % ({' and '.join(faster)})" if faster else
                   "No significant decrease at 5 %")
        doc(f"Welch's t test, one-sided (heuristic faster than random): quickest p = "
            f"{fmt_p(ps['quickest'])}, most p = {fmt_p(ps['most'])}. {finding}: "
            f"{doc.verdict(not faster, 'no decrease against random: ' + label)} with the "
            "paper.", "")
        if name == "fig9b-tank":
            tank, placeholders = expected_seconds(runs), expected_seconds(res["fig9b"][0])
            if tank and placeholders:
                doc(f"Expected seconds per configuration (E1, E2, E3): the tank's "
                    f"{tank[0]:.2f}, {tank[1]:.2f}, {tank[2]:.2f} (the dearest "
                    f"{max(tank) / min(tank):.2f} times the quickest), the placeholders' "
                    f"{placeholders[0]:.2f}, {placeholders[1]:.2f}, {placeholders[2]:.2f} "
                    f"({max(placeholders) / min(placeholders):.2f} times). The more unequal "
                    "they are, the more the choice of sites can save (Fig. 9(c) makes one 100 "
                    "times dearer).", "")


def part_fig9c(doc, res, cmdline):
    runs, _ = res["fig9c"]
    doc("## Fig. 9(c): one configuration 100 times dearer (cases 1-3)", "",
        f"> {QUOTES['fig9c']}", "",
        f"`experiments/paper/fig9c.yaml`, the paper's preset, {counts_text(runs)}. Case k: "
        "configuration k expects 100 s, the other two 1 s (`--rates caseK`).", "")
    rows = []
    fastest_ok = 0
    most_slower = 0
    for case in ("case1", "case2", "case3"):
        x = {h: ok_values(runs, heuristic=h, rates=case) for h in HEURISTICS}
        best_other = min(("most", "random"), key=lambda h: np.mean(x[h]))
        p_best = welch(x[best_other], x["quickest"], "less")  # another faster than quickest?
        fastest = np.mean(x["quickest"]) <= np.mean(x[best_other]) or not p_best < ALPHA
        p_most = welch(x["most"], x["random"], "greater")
        slower = p_most < ALPHA
        fastest_ok += fastest
        most_slower += slower
        rows.append([case] + [fmt_ci(x[h]) for h in HEURISTICS] +
                    [f"{'yes' if fastest else 'no'} (p = {fmt_p(p_best)} that {best_other} is "
                     f"faster)", f"{'yes' if slower else 'no'} (p = {fmt_p(p_most)})"])
    doc.table(["rates", "quickest", "most", "random", "quickest fastest or tied",
               "most slower than random"], rows)
    doc("Time per cube in seconds, mean [95 % t interval]; Welch's t tests, one-sided, 5 %.", "",
        f"Quickest fastest or tied in {fastest_ok} of 3 cases (paper: 3): "
        f"{doc.verdict(fastest_ok == 3, 'quickest fastest or tied in all three cases')}. Most "
        f"slower than random in {most_slower} of 3 (paper: 2): "
        f"{doc.verdict(most_slower == 2, 'most slower than random in two cases')}.", "")
    doc("**The configuration mix** (summary.json's `configuration_counts`, as a share of the "
        "cubes placed, mean over the runs): which configurations each heuristic fills.", "")
    rows = []
    ok = runs[runs["status"] == "ok"]
    for case in ("case1", "case2", "case3"):
        for h in HEURISTICS:
            r = ok[(ok["rates"] == case) & (ok["heuristic"] == h)]
            if r.empty:
                continue
            placed = r["placed"].astype(float)
            shares = [f"{np.mean(r[f'configuration_counts.k{k}'] / placed):.3f}"
                      for k in (1, 2, 3)]
            rows.append([case, h] + shares)
    doc.table(["rates", "heuristic", "k = 1", "k = 2", "k = 3"], rows)
    lines = []
    for case, k in (("case1", 1), ("case2", 2), ("case3", 3)):
        share = {}
        for h in HEURISTICS:
            r = ok[(ok["rates"] == case) & (ok["heuristic"] == h)]
            if not r.empty:
                share[h] = float(np.mean(r[f"configuration_counts.k{k}"] /
                                         r["placed"].astype(float)))
        if share:
            low = min(share, key=share.get)
            lines.append(f"- {case}: the expensive configuration k = {k} is the share "
                         + ", ".join(f"{share[h]:.3f} ({h})" for h in share)
                         + f" of the cubes; {low} fills it least.")
    doc("Where the dear configuration goes:", "", *lines, "")


def part_fig10(doc, res, cmdline):
    runs, _ = res["fig10"]
    shapes = list(dict.fromkeys(runs["shape"].astype(str)))
    doc("## Fig. 10: other shapes, configuration 2 expensive", "", f"> {QUOTES['fig10']}", "",
        f"`experiments/paper/fig10.yaml`, `--rates case2`, the paper's preset, "
        f"{counts_text(runs)}. The paper's four shapes are pictured only; we use built-in shapes "
        "of other topologies (`swarmbuild shapes`): `eiffel` (the paper's Eiffel: legs and "
        "platforms in loops through the ground), `arch` (arches: closed loops), `cantilever` "
        "(overhangs) and `shell` (a hollow box with a door and an inner pillar: an enclosed "
        "space, where the preset's `3d-open` world matters).", "")
    rows = []
    agree_all = True
    for s in shapes:
        x = {h: ok_values(runs, heuristic=h, shape=s) for h in HEURISTICS}
        pq_m = welch(x["quickest"], x["most"], "less")
        pq_r = welch(x["quickest"], x["random"], "less")
        pm_r = welch(x["most"], x["random"], "two-sided")
        longer = pm_r < ALPHA and np.mean(x["most"]) > np.mean(x["random"])
        quick_ok = pq_m < ALPHA and pq_r < ALPHA
        most_ok = (not pm_r < ALPHA) if s == "eiffel" else longer
        agree_all &= quick_ok and most_ok
        rows.append([s, int(runs[runs["shape"] == s]["cubes"].iloc[0])] +
                    [fmt_ci(x[h]) for h in HEURISTICS] +
                    [f"{fmt_p(pq_m)} / {fmt_p(pq_r)}",
                     f"{fmt_p(pm_r)} ({'longer' if longer else 'not longer'})",
                     doc.verdict(quick_ok and most_ok,
                                 f"{s}: quickest shortest, most "
                                 + ("no different from random" if s == "eiffel" else
                                    "longer than random"))])
    doc.table(["shape", "cubes", "quickest", "most", "random",
               "p: quickest < most / < random", "p: most vs random", "verdict"], rows)
    doc("Welch's t tests (quickest: one-sided; most against random: two-sided), 5 %. The paper "
        "expects most longer than random on every shape but the Eiffel, where no difference. "
        f"All shapes: {verdict(agree_all)}.", "")


def part_fig11a(doc, res, cmdline):
    runs, _ = res["fig11a"]
    samples = sorted(runs["samples"].astype(int).unique())
    doc("## Fig. 11(a): samples per stage", "", f"> {QUOTES['fig11a']}", "",
        f"> {QUOTES['fig11a-beyond']}", "", f"> {QUOTES['fig11a-exp']}", "",
        f"`experiments/paper/fig11a.yaml`, N = 4, the paper's preset, {counts_text(runs)}.", "")
    rows = []
    for rates in ("case2", "experimental"):
        for h in ("quickest", "random"):
            rows.append([rates, h] + [fmt_ci(ok_values(runs, heuristic=h, rates=rates, samples=s))
                                      for s in samples])
    doc.table(["rates", "heuristic"] + [f"S = {s}" for s in samples], rows)
    lo, mid, hi = samples[0], (40 if 40 in samples else samples[-1]), samples[-1]
    lines = []
    all_ok = True
    for h in ("quickest", "random"):
        x = {s: ok_values(runs, heuristic=h, rates="case2", samples=s) for s in samples}
        p_fall = welch(x[lo], x[mid], "greater")
        falls = p_fall < ALPHA
        line = f"- case2, {h}: S = {lo} slower than S = {mid}: p = {fmt_p(p_fall)}"
        ok = falls
        if hi != mid:
            p_beyond = welch(x[mid], x[hi], "greater")
            ok = ok and not p_beyond < ALPHA
            line += f"; S = {mid} slower than S = {hi}: p = {fmt_p(p_beyond)}"
        all_ok &= ok
        claim = f"case2, {h}: S = {lo} slower than S = {mid}" + (
            f", S = {mid} not slower than S = {hi}" if hi != mid else "")
        lines.append(line + f" ({doc.verdict(ok, claim)}).")
        xe = [ok_values(runs, heuristic=h, rates="experimental", samples=s) for s in samples]
        xe = [v for v in xe if len(v) >= 2]
        p_anova = float(stats.f_oneway(*xe).pvalue) if len(xe) >= 2 else float("nan")
        exp_ok = not p_anova < ALPHA
        all_ok &= exp_ok
        lines.append(f"- experimental, {h}: one-way ANOVA over S: p = {fmt_p(p_anova)} "
                     f"({'no change' if exp_ok else 'a change'}: "
                     f"{doc.verdict(exp_ok, f'experimental, {h}: no change with S')}).")
    doc("Welch's t tests one-sided, ANOVA (SciPy's f_oneway), 5 %:", "", *lines, "",
        f"All: {verdict(all_ok)}.", "")


def part_fig11bc(doc, res, cmdline):
    frames = [res[n][0] for n in experiment_files("fig11bc") if n in res]
    runs = pd.concat(frames, ignore_index=True)
    sites = sorted(runs["sites"].astype(int).unique())
    doc("## Fig. 11(b, c): parallel promotion sites, S = 10 N", "", f"> {QUOTES['fig11b']}", "",
        f"> {QUOTES['fig11b-dim']}", "", f"> {QUOTES['fig11c']}", "", f"> {QUOTES['fig11c-cap']}",
        "", f"`experiments/paper/fig11bc-nNN.yaml` (one file per N: the sweep's grid is a "
        f"product, S = 10 N is not), the paper's preset, {counts_text(runs)}.", "")
    rows = []
    for rates in ("experimental", "case2"):
        for h in ("quickest", "random"):
            rows.append([rates, h] + [fmt_ci(ok_values(runs, heuristic=h, rates=rates, sites=n))
                                      for n in sites])
    doc.table(["rates", "heuristic"] + [f"N = {n}" for n in sites], rows)
    lines = []
    b_ok = True
    for rates in ("experimental", "case2"):
        for h in ("quickest", "random"):
            m = [np.mean(ok_values(runs, heuristic=h, rates=rates, sites=n)) for n in sites]
            falls = all(a > b for a, b in zip(m, m[1:]))
            drops = [a - b for a, b in zip(m, m[1:])]
            dim = len(drops) < 2 or drops[-1] < drops[0]
            b_ok &= falls and dim
            lines.append(f"- {rates}, {h}: falls at every step: {'yes' if falls else 'no'}; "
                         f"first drop {drops[0]:.3f} s, last {drops[-1]:.3f} s "
                         f"({'diminishing' if dim else 'not diminishing'})." if drops else
                         f"- {rates}, {h}: one N only.")
    doc("Fig. 11(b), means:", "", *lines, "", f"Falls with diminishing returns: "
        f"{doc.verdict(b_ok, 'time per cube falls with N, with diminishing returns')}.",
        "")
    rows = []
    red = []
    for n in sites:
        q = ok_values(runs, heuristic="quickest", rates="case2", sites=n)
        r = ok_values(runs, heuristic="random", rates="case2", sites=n)
        point, lo, hi = reduction_ci(q, r)
        red.append(point)
        rows.append([n, f"{100 * point:.1f} % [{100 * lo:.1f}, {100 * hi:.1f}]"])
    doc("Fig. 11(c): quickest's reduction of the time per cube against random, case2, "
        "1 - quickest / random, with a 95 % bootstrap interval (2,000 resamples, seed 1):", "")
    doc.table(["N", "reduction"], rows)
    c_ok = len(red) >= 2 and red[0] > red[-1]
    doc(f"Falls from N = {sites[0]} to N = {sites[-1]} ({100 * red[0]:.1f} % to "
        f"{100 * red[-1]:.1f} %; paper: about 20 % to 5-7 %): "
        f"{doc.verdict(c_ok, 'quickest saves less against random as N grows')} in direction; "
        "the sizes are compared in the table.", "")


def part_fig12(doc, res, cmdline, out, plots):
    runs, sweep_dir = res["fig12"]
    ok = runs[runs["status"] == "ok"]
    doc("## Fig. 12 and section 6.5: the estimate of the time remaining", "",
        f"> {QUOTES['fig12']}", "", f"> {QUOTES['fig12-eval']}", "",
        f"`experiments/paper/fig12.yaml`: the hand, quickest, experimental placeholder rates, "
        f"the paper's preset, {counts_text(runs)}. At every stage stages.csv holds the estimate "
        "of the time left with its two 95 % intervals: `normal_*` for the sampling uncertainty "
        "(section 6.5.1), `gamma_*` adding the exponential arrivals (6.5.2). The truth is the "
        "run's total time less the stage's time.", "")
    stage_frames = []
    for _, row in ok.iterrows():
        d = sweep_dir / "runs" / row["condition"] / f"seed-{int(row['seed'])}"
        s = pd.read_csv(d / "stages.csv")
        s["truth"] = float(row["total_time"]) - s["t"]
        s["seed"] = int(row["seed"])
        stage_frames.append(s.dropna(subset=["estimate"]))
    st = pd.concat(stage_frames, ignore_index=True)
    st = st[st["truth"] > 0]
    first = plots / "paper-fig12.png"
    one = st[st["seed"] == st["seed"].min()]
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, ax = plt.subplots(figsize=(7, 4.2))
    ax.fill_between(one["t"], one["gamma_low"], one["gamma_high"], color="tab:blue", alpha=0.2,
                    label="95 % with arrivals (gamma)")
    ax.fill_between(one["t"], one["normal_low"], one["normal_high"], color="tab:orange",
                    alpha=0.6, label="95 % sampling (normal)")
    ax.plot(one["t"], one["estimate"], color="tab:orange", lw=1, label="estimate")
    ax.plot(one["t"], one["truth"], color="k", lw=1.2, label="truth")
    if "calibrated_estimate" in one.columns and one["calibrated_estimate"].notna().all():
        ax.plot(one["t"], one["calibrated_low"], "g--", lw=0.8, label="calibrated 95 %")
        ax.plot(one["t"], one["calibrated_high"], "g--", lw=0.8)
    ax.set_xlabel("simulated time, s")
    ax.set_ylabel("time remaining, s")
    ax.set_title(f"One run (seed {int(one['seed'].iloc[0])}): time remaining, estimated and true")
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(first, dpi=110)
    plt.close(fig)
    doc(f"![Fig. 12]({first.name})", "")  # the plots lie beside the page

    def inside(lo, hi):
        return ((st["truth"] >= st[lo]) & (st["truth"] <= st[hi])).to_numpy()

    rows = []
    intervals = [("sampling (normal)", "normal_low", "normal_high"),
                 ("with arrivals (gamma)", "gamma_low", "gamma_high")]
    # The calibrated columns are always there, empty unless the runs had --calibrated-estimate.
    calibrated = ("calibrated_estimate", "calibrated_low", "calibrated_high")
    if all(c in st.columns and st[c].notna().all() for c in calibrated):
        intervals.append(("calibrated", "calibrated_low", "calibrated_high"))
    one_in = {}
    for label, lo, hi in intervals:
        per_run = st.assign(i=inside(lo, hi)).groupby("seed")["i"].mean().to_numpy()
        firsts = st.groupby("seed").head(1)
        f_in = ((firsts["truth"] >= firsts[lo]) & (firsts["truth"] <= firsts[hi])).to_numpy()
        one_in[label] = float(np.mean(inside(lo, hi)[st["seed"].to_numpy() ==
                                                      one["seed"].iloc[0]]))
        rows.append([label, f"{100 * np.mean(inside(lo, hi)):.1f} %",
                     f"{100 * mean_ci(per_run)[0]:.1f} % [{100 * mean_ci(per_run)[1]:.1f}, "
                     f"{100 * mean_ci(per_run)[2]:.1f}]",
                     f"{int(f_in.sum())} of {len(f_in)}"])
    majority = "the truth inside the gamma interval for the majority of the run plotted"
    doc(f"In the run plotted, the truth lies inside the gamma interval at "
        f"{100 * one_in['with arrivals (gamma)']:.0f} % of its stages (paper: \"the majority\"): "
        f"{doc.verdict(one_in['with arrivals (gamma)'] > 0.5, majority)}.", "")
    doc(f"Over the {len(ok)} runs ({len(st)} stages with something left):", "")
    doc.table(["95 % interval", "stages with the truth inside", "per run: mean [95 % t]",
               "runs whose total lies in the first stage's interval"], rows)
    doc("A 95 % interval should hold the truth about 95 % of the time; our copy of the paper "
        "stops before it gives its own count.", "")


def plan_seconds(a, k, samples):
    """Median wall time of `swarmbuild plan` on pyramid:K over 3 seeds, and the cubes."""
    walls = []
    for rep in range(3):
        t0 = time.perf_counter()
        proc = subprocess.run([a.binary, "plan", "--shape", f"pyramid:{k}", "--samples",
                               str(samples), "--sites", "4", "--threads", "1", "--seed",
                               str(rep + 1), "--preset", "paper"],
                              capture_output=True, text=True, check=True)
        walls.append(time.perf_counter() - t0)
    return float(np.median(walls)), json.loads(proc.stdout)["cubes"]


def part_scaling(doc, a, out, plots):
    sizes = TINY_SCALING_SIZES if a.tiny else SCALING_SIZES
    rows = []
    data = []
    for k in sizes:
        n = (k + 1) // 2
        big = int(min(200000, max(40, 4e7 / (n * (2 * n - 1) * (2 * n + 1) // 3))))
        w40, cubes = plan_seconds(a, k, 40)
        wbig, _ = plan_seconds(a, k, big)
        w1, _ = plan_seconds(a, k, 1)
        # 40 samples' share of the difference: the process's start and the load cancel.
        sampling = max(wbig - w1, 1e-6) * 40 / (big - 1)
        data.append((cubes, sampling))
        rows.append([f"pyramid:{k}", f"{cubes:,}", f"{w40:.3f}", f"{w1:.3f}", f"{big:,}",
                     f"{wbig:.3f}", f"{1000 * sampling:.2f}",
                     f"{1e9 * sampling / 40 / cubes:.1f}"])
        print(f"reproduce: plan pyramid:{k} ({cubes} cubes): {w40:.3f} s, sampling "
              f"{sampling:.3f} s", flush=True)
    doc("## The scaling of the computation with the number of modules", "",
        f"> {QUOTES['scaling']}", "",
        "Our copy of the paper stops before this analysis; we measure ours on generated stepped "
        "pyramids (`pyramid:K`, K odd: square layers K x K, K - 2, ..., 1). One stage's plan, "
        "`swarmbuild plan --shape pyramid:K --samples S --sites 4 --threads 1 --preset paper`, "
        "the first and dearest stage (nothing built: each sample removes every cube), wall time "
        "of the whole process, median of 3 seeds, with S = 40, S = 1 and a large S (about 40 "
        "million removals, so that the sampling outweighs the process's start); the sampling "
        "time of a stage of 40 samples is the large S's excess over S = 1, scaled to 40 "
        "samples (the start and the shape's load cancel). Measured on this project's shared "
        "2-core machine with other work running.", "")
    doc("<!-- wall-clock -->")  # timings of this machine: scripts/check_docs.sh skips them
    doc.table(["shape", "cubes", "plan S = 40, s", "plan S = 1, s", "large S", "plan large S, s",
               "40 samples, ms", "ns per cube removed"], rows)
    if len(data) >= 2:
        x = np.log([d[0] for d in data])
        y = np.log([d[1] for d in data])
        slope = float(np.polyfit(x[-3:], y[-3:], 1)[0])
        doc("<!-- wall-clock -->")
        doc(f"Log-log slope of the sampling time over the three largest shapes: {slope:.2f} "
            "(1 is linear in the cubes).", "")
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
        fig, ax = plt.subplots(figsize=(5.5, 4))
        ax.loglog([d[0] for d in data], [d[1] for d in data], "o-")
        ax.set_xlabel("cubes in the target")
        ax.set_ylabel("one stage's sampling (S = 40), wall s")
        ax.grid(True, which="both", alpha=0.3)
        fig.tight_layout()
        png = plots / "paper-scaling.png"
        fig.savefig(png, dpi=110)
        plt.close(fig)
        doc(f"![scaling]({png.name})", "")


# --------------------------------------------------------------------------------------- main

def argv_without_doc():
    """This call's arguments less --doc FILE: the page names the command that regenerates it."""
    args, skip = [], False
    for arg in sys.argv[1:]:
        if skip:
            skip = False
        elif arg == "--doc":
            skip = True
        elif not arg.startswith("--doc="):
            args.append(arg)
    return args


def main():
    p = argparse.ArgumentParser(description=__doc__,
                                formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--out", default="out/paper", help="where the sweeps go (default out/paper)")
    p.add_argument("--doc", help="the markdown to write (default docs/paper-results.md; with "
                                 "--tiny OUT/paper-results.md)")
    p.add_argument("--runs-scale", default="1",
                   help="multiplies the paper's run counts (default 1: the paper's); "
                        "F,PART=G,... gives parts their own factor")
    p.add_argument("--jobs", type=int, default=2, help="runs at a time (default 2)")
    p.add_argument("--only", default=",".join(PARTS), help="parts to run: " + ", ".join(PARTS))
    p.add_argument("--tiny", action="store_true", help="the ctest version: 2 runs, small shapes")
    p.add_argument("--binary", default=str(ROOT / "build" / "bin" / "swarmbuild"))
    a = p.parse_args()
    a.scales = parse_scale(a.runs_scale)
    if a.scales is None:
        print(f"reproduce: error: --runs-scale {a.runs_scale}: expected a number > 0, or "
              f"F,PART=G,... with parts among {', '.join(PARTS)} or experiments/paper/ names",
              file=sys.stderr)
        return 2
    parts = [s.strip() for s in a.only.split(",") if s.strip()]
    for part in parts:
        if part not in PARTS:
            print(f"reproduce: error: --only {part}: expected one of {', '.join(PARTS)}",
                  file=sys.stderr)
            return 2
    check_quotes()
    out = Path(a.out).resolve()
    out.mkdir(parents=True, exist_ok=True)
    doc_path = Path(a.doc) if a.doc else (out / "paper-results.md" if a.tiny else
                                          ROOT / "docs" / "paper-results.md")
    doc_path = doc_path.resolve()
    plots = doc_path.parent
    start = time.time()

    res = {}
    sweep_dirs = []
    tank_rates, trials = None, None
    if "fig9b" in parts:
        tank_rates, trials = run_tank(out, a)
        r = json.loads(tank_rates.read_text())
        res["tank_rates_text"] = (f"`swarmbuild tank --trials {trials} --seed 1` gave "
                                  + json.dumps(r))
    for part in parts:
        if part == "scaling":
            continue
        for name in experiment_files(part):
            path = prepare(name, a, out, tank_rates)
            if path is not None:
                res[name] = run_sweep(path, out, a)
                sweep_dirs.append(res[name][1])

    doc = Doc()
    invocation = "scripts/reproduce_paper.sh " + " ".join(shlex.quote(s) for s in argv_without_doc())
    doc("# The paper's section 6, reproduced", "",
        "Tolley & Lipson (IJRR 2011), section 6: each claim in the paper's words, our figure "
        "with its 95 % interval, and whether they agree, by a statistical test at 5 %. Made by",
        "", "```sh", invocation.strip(), "```",
        # scripts/check_docs.sh --all reruns this into a file of its own and compares the pages.
        f"<!-- check-file-slow: {invocation.strip()} --doc {{out}} -->", "",
        f"from the experiment files in `experiments/paper/`, run by `scripts/sweep.sh` into "
        f"`{a.out}/sweeps/` (each sweep's runs.csv, summary.csv and report.md are there). "
        "Runs per condition: the paper's counts (150, 150, 50, 120)"
        + ("" if a.runs_scale == "1" else f" times `--runs-scale {a.runs_scale}`")
        + f"{' (the tiny test version)' if a.tiny else ''}; each section gives its own.", "",
        "**Rates.** Unless a section says otherwise the figures use the paper's experimental "
        "rates as the named placeholders `experimental` (our copy of the paper lacks the numbers "
        "of its Fig. 8(d); `swarmbuild assemble --help` shows them) or the test cases "
        "`case1`-`case3` (100 s for one configuration, 1 s for the others). Fig. 9(b) is also "
        "run with the rates the Box2D tank measures (`swarmbuild tank`).", "",
        "**Preset.** Every figure uses `--preset paper`: each site safe on its own "
        "(`--site-safety none`) and the `3d-open` world (no free path asked of hollow shapes' "
        "insides), the paper's choices. Our defaults (joint site safety, the `3d` world) "
        "differ on every shape in site safety, and on shapes with enclosed space in "
        "reachability; Fig. 9(b) is given with both.", "",
        "**Running it.** `scripts/reproduce_paper.sh` with no options runs the paper's counts "
        "(6,420 runs; the last line of this page says how long they took here, and the "
        "sweep's Slurm profile spreads them over a cluster's nodes). "
        "`--runs-scale F` (or `F,PART=G,...`) shrinks the counts, `--only PARTS` runs some "
        "parts, and a second call resumes: runs already done are kept.", "")
    summary_at = len(doc.lines)
    if "fig9b" in parts:
        part_fig9b(doc, res, invocation)
    if "fig9c" in parts:
        part_fig9c(doc, res, invocation)
    if "fig10" in parts:
        part_fig10(doc, res, invocation)
    if "fig11a" in parts:
        part_fig11a(doc, res, invocation)
    if "fig11bc" in parts:
        part_fig11bc(doc, res, invocation)
    if "fig12" in parts:
        part_fig12(doc, res, invocation, out, plots)
    if "scaling" in parts:
        part_scaling(doc, a, out, plots)
    if doc.verdicts:
        agree = sum(ok for _, _, ok in doc.verdicts)
        summary = Doc()
        summary("## Summary", "",
                f"{agree} of the {len(doc.verdicts)} claims tested agree with the paper; each "
                "section below gives the figures and the test.", "")
        summary.table(["section", "claim", "verdict"],
                      [[section, claim, verdict(ok)] for section, claim, ok in doc.verdicts])
        doc.lines[summary_at:summary_at] = summary.lines
    runs_total, runs_seconds, span = run_seconds(sweep_dirs)
    doc(f"On this project's shared 2-core machine, {a.jobs} at a time, the {runs_total:,} runs "
        f"took {runs_seconds / 60:.1f} min of wall time in all (each from its start to its end, "
        f"as its manifest.json has them), the sweeps {span / 60:.1f} min of wall time from the "
        "first run's start to the last one's end (with the checks of each run and any pause "
        f"between calls), and this call of the script {(time.time() - start) / 60:.1f} min of "
        "wall time (a call that resumes keeps the runs already done).")
    doc_path.parent.mkdir(parents=True, exist_ok=True)
    doc_path.write_text("\n".join(doc.lines) + "\n")
    print(f"reproduce: wrote {doc_path}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
