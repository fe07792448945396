"""A sweep's results, from its plan and its runs' files.

  runs.csv      one row per run: the experiment's name, every fixed and grid key, the seed, the
                status (ok, failed, missing) and its reason, what the file's `require` found
                unmet ("" when all is met), and every scalar of the run's
                summary.json (nested objects as `outer.inner`; a key equal to a flag column is
                left out: it says the same).
  summary.csv   one row per condition: n (runs), n_ok, n_failed, n_missing, the completion rate
                with its 95 % Wilson interval, and for each numeric result over the ok runs the
                mean, standard deviation and 95 % Student-t interval (RESULT_mean, _sd,
                _ci_low, _ci_high). Completion times (total_time, time_per_cube) of a condition
                with unfinished runs have no mean: they are summarised as survival, the
                Kaplan-Meier median of total_time with its 95 % interval (total_time_km_*).
  survival.csv  the Kaplan-Meier curves of total_time: condition, time, fraction not complete.
  report.md     the setting, the runs, the failures with their reasons, a table of the main
                results, and the plots (RESULT.png): each against the first grid key, one line
                per value of the second (per combination of the others), with 95 % intervals.
"""
import json
import math
import warnings
from pathlib import Path

import numpy as np
import pandas as pd
from scipy import stats
from statsmodels.duration.survfunc import SurvfuncRight
from statsmodels.stats.proportion import proportion_confint

import study_common

DEFAULT_RESULTS = ["total_time", "time_per_cube", "completion_rate"]
COMPLETION_TIMES = ["total_time", "time_per_cube"]


def flatten(obj, prefix=""):
    out = {}
    for k, v in obj.items():
        key = f"{prefix}{k}"
        if isinstance(v, dict):
            out.update(flatten(v, key + "."))
        elif not isinstance(v, list):
            out[key] = v
    return out


def run_rows(out, plan):
    conditions = {c["id"]: c for c in plan["conditions"]}
    param_keys = list(plan["fixed"]) + list(plan["grid"])
    reserved = {"experiment", "condition", "seed", "status", "reason", "unmet"} | set(param_keys)
    rows = []
    for run_id, run in plan["runs"].items():
        c = conditions[run["condition"]]
        row = {"experiment": plan["name"], "condition": c["id"]}
        for k in param_keys:
            v = c["flags"][k]
            row[k] = " ".join(map(str, v)) if isinstance(v, list) else v
        row["seed"] = run["seed"]
        status_path = out / "runs" / f"{run_id}.status.json"
        if status_path.is_file():
            st = json.loads(status_path.read_text())
            row["status"], row["reason"] = st["status"], st["reason"]
        else:
            row["status"], row["reason"] = "missing", "not run yet, or killed before it finished"
        row["unmet"] = ""
        summary_path = out / "runs" / run_id / "summary.json"
        if row["status"] != "missing" and summary_path.is_file():
            summary = flatten(json.loads(summary_path.read_text()))
            if row["status"] == "ok":
                row["unmet"] = "; ".join(
                    f"{k} = {summary.get(k, 'missing')} (required: {v})"
                    for k, v in plan.get("require", {}).items() if summary.get(k) != v)
            for k, v in summary.items():
                if k not in reserved:
                    row[k] = v
        rows.append(row)
    return rows


def t_interval(values):
    n = len(values)
    if n == 0:
        return math.nan, math.nan, math.nan, math.nan
    mean = float(np.mean(values))
    if n == 1:
        return mean, math.nan, math.nan, math.nan
    sd = float(np.std(values, ddof=1))
    if sd == 0:
        return mean, 0.0, mean, mean
    low, high = stats.t.interval(0.95, n - 1, loc=mean, scale=sd / math.sqrt(n))
    return mean, sd, float(low), float(high)


def kaplan_meier(times, complete):
    """Median completion time with its 95 % interval, and the curve (time, fraction left)."""
    sf = SurvfuncRight(np.asarray(times, float), np.asarray(complete, int))
    median = float(sf.quantile(0.5))
    # The interval's log-log transform divides by zero where the curve is 0 or 1: those ends
    # come out as NaN (no bound), not as warnings.
    with warnings.catch_warnings(), np.errstate(all="ignore"):
        warnings.simplefilter("ignore")
        try:
            low, high = sf.quantile_ci(0.5)
        except (ValueError, ZeroDivisionError, FloatingPointError):
            low, high = math.nan, math.nan
    curve = list(zip(sf.surv_times.tolist(), sf.surv_prob.tolist()))
    return median, float(low), float(high), curve


def summarise(runs, plan):
    grid_keys = list(plan["grid"])
    param_keys = set(plan["fixed"]) | set(grid_keys) | {"seed"}
    ok_all = runs[runs["status"] == "ok"]
    numeric = [c for c in ok_all.select_dtypes(include="number").columns if c not in param_keys]
    rows, curves, censored = [], [], []
    for c in plan["conditions"]:
        sel = runs[runs["condition"] == c["id"]]
        ok = sel[sel["status"] == "ok"]
        row = {"experiment": plan["name"], "condition": c["id"]}
        row.update(c["grid"])
        row["n"] = len(sel)
        row["n_ok"] = len(ok)
        row["n_failed"] = int((sel["status"] == "failed").sum())
        row["n_missing"] = int((sel["status"] == "missing").sum())
        complete = ok["complete"].astype(bool) if "complete" in ok else pd.Series([], dtype=bool)
        n_complete = int(complete.sum())
        row["completion_rate"] = n_complete / len(ok) if len(ok) else math.nan
        if len(ok):
            low, high = proportion_confint(n_complete, len(ok), alpha=0.05, method="wilson")
            row["completion_rate_ci_low"], row["completion_rate_ci_high"] = low, high
        else:
            row["completion_rate_ci_low"] = row["completion_rate_ci_high"] = math.nan
        unfinished = len(ok) > 0 and n_complete < len(ok)
        row["survival"] = unfinished
        for col in numeric:
            values = ok[col].dropna().astype(float).tolist() if col in ok else []
            mean, sd, low, high = t_interval(values)
            if unfinished and col in COMPLETION_TIMES:
                mean = sd = low = high = math.nan
            row[f"{col}_mean"], row[f"{col}_sd"] = mean, sd
            row[f"{col}_ci_low"], row[f"{col}_ci_high"] = low, high
        if len(ok) and "total_time" in ok:
            median, low, high, curve = kaplan_meier(ok["total_time"].astype(float), complete)
            row["total_time_km_median"] = median
            row["total_time_km_ci_low"], row["total_time_km_ci_high"] = low, high
            curves += [{"condition": c["id"], "time": t, "not_complete": s} for t, s in curve]
            if unfinished:
                censored.append(c)
        rows.append(row)
    curves = pd.DataFrame(curves, columns=["condition", "time", "not_complete"])
    return pd.DataFrame(rows), curves, censored


def _label(c, keys):
    return ", ".join(f"{k}={c['grid'][k]}" for k in keys) or "all"


def plot(out, plan, summary, result):
    """RESULT.png: the result against the first grid key, one line per value of the others."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    keys = list(plan["grid"])
    if not keys:
        return None
    x_key, line_keys = keys[0], keys[1:]
    mean_col = result if result == "completion_rate" else f"{result}_mean"
    if mean_col not in summary:
        return None
    xs_all = list(dict.fromkeys(c["grid"][x_key] for c in plan["conditions"]))
    numeric_x = all(isinstance(v, (int, float)) and not isinstance(v, bool) for v in xs_all)
    position = {v: (v if numeric_x else i) for i, v in enumerate(xs_all)}
    fig, ax = plt.subplots(figsize=(6.4, 4.2))
    plotted = []
    lines = {}
    for c in plan["conditions"]:
        lines.setdefault(_label(c, line_keys), []).append(c)
    for label, conds in lines.items():
        xs, ys, lo, hi, km = [], [], [], [], []
        for c in conds:
            r = summary[summary["condition"] == c["id"]].iloc[0]
            y, low, high = r[mean_col], r.get(f"{result}_ci_low"), r.get(f"{result}_ci_high")
            from_km = result == "total_time" and bool(r["survival"])
            if from_km:
                y, low, high = (r["total_time_km_median"], r["total_time_km_ci_low"],
                                r["total_time_km_ci_high"])
            if y is None or (isinstance(y, float) and math.isnan(y)):
                continue
            xs.append(position[c["grid"][x_key]])
            ys.append(y)
            lo.append(y - low if low == low and low is not None else 0)
            hi.append(high - y if high == high and high is not None else 0)
            km.append(from_km)
        if not xs:
            continue
        plotted += ys
        bars = ax.errorbar(xs, ys, yerr=[lo, hi], marker="o", capsize=3, label=label)
        kx = [x for x, k in zip(xs, km) if k]
        ky = [y for y, k in zip(ys, km) if k]
        if kx:
            ax.plot(kx, ky, "o", mfc="white", color=bars[0].get_color())
    if numeric_x:
        positive = [v for v in xs_all if v > 0]
        if len(positive) == len(xs_all) and max(positive) / min(positive) >= 20:
            ax.set_xscale("log")
    else:
        ax.set_xticks(range(len(xs_all)), [str(v) for v in xs_all])
    # A result spanning a factor of 20 or more (completion time against robots) reads on a log
    # axis, as the x axis does.
    if plotted and min(plotted) > 0 and max(plotted) / min(plotted) >= 20:
        ax.set_yscale("log")
    ax.set_xlabel(x_key)
    ax.set_ylabel(result + (" (hollow: Kaplan-Meier median)" if result == "total_time" else ""))
    ax.set_title(f"{plan['name']}: {result}, 95 % intervals, {len(plan['seeds'])} seeds")
    ax.grid(True, which="both", alpha=0.3)
    if line_keys:
        ax.legend(fontsize="small")
    fig.tight_layout()
    name = f"{result}.png"
    fig.savefig(out / name, dpi=110)
    plt.close(fig)
    return name


def fmt(v):
    if v is None or (isinstance(v, float) and math.isnan(v)):
        return ""
    if isinstance(v, float):
        return f"{v:.0f}" if abs(v) >= 1e4 else f"{v:.4g}"
    return str(v)


def write(out, plan):
    out = Path(out)
    runs = pd.DataFrame(run_rows(out, plan))
    runs.to_csv(out / "runs.csv", index=False)
    # Read back as a user would, so that the summary sees the same types.
    runs = pd.read_csv(out / "runs.csv")
    summary, curves, censored = summarise(runs, plan)
    summary.to_csv(out / "summary.csv", index=False)
    curves.to_csv(out / "survival.csv", index=False)

    results = [r for r in (plan["results"] or DEFAULT_RESULTS)
               if r == "completion_rate" or f"{r}_mean" in summary]
    plots = [p for p in (plot(out, plan, summary, r) for r in results) if p]

    lines = [f"# {plan['name']}", "",
             f"`swarmbuild {plan['command']}`, from {plan['file']}; seeds "
             f"{', '.join(map(str, plan['seeds']))}.", ""]
    if plan["fixed"]:
        lines += ["Fixed: " + ", ".join(f"`--{k} {v}`" for k, v in plan["fixed"].items()), ""]
    if plan["grid"]:
        lines += ["Grid: " + "; ".join(f"`--{k}` in {', '.join(map(str, v))}"
                                       for k, v in plan["grid"].items()), ""]
    counts = runs["status"].value_counts().to_dict()
    lines += [f"Runs: {len(runs)}: {counts.get('ok', 0)} ok, {counts.get('failed', 0)} failed, "
              f"{counts.get('missing', 0)} missing.", ""]
    unmet = runs[runs["unmet"].fillna("") != ""]
    if plan.get("require"):
        lines += ["Required of every run: " + ", ".join(
            f"{k} = {v}" for k, v in plan["require"].items()) + f"; not met by {len(unmet)} runs.",
            ""]
    if len(unmet):
        lines += ["## Requirements not met", "", study_common.markdown_table(
            [{"run": f"{r.condition}/seed-{r.seed}", "found": r.unmet}
             for r in unmet.itertuples()], ["run", "found"]), ""]
    failed = runs[runs["status"] == "failed"]
    if len(failed):
        lines += ["## Failed runs", "", study_common.markdown_table(
            [{"run": f"{r.condition}/seed-{r.seed}", "reason": r.reason}
             for r in failed.itertuples()], ["run", "reason"]), ""]
    if censored:
        lines += ["## Unfinished runs: survival", "",
                  "Some runs of these conditions did not complete, so their completion times "
                  "are summarised as survival: the Kaplan-Meier median of total_time (runs that "
                  "stopped early count as censored at their stop time), with its 95 % "
                  "interval, and the curve in survival.csv. Their means of total_time and "
                  "time_per_cube are left empty.", "",
                  study_common.markdown_table(
                      [{"condition": _label(c, list(plan["grid"])),
                        "completion rate": fmt(summary.loc[summary["condition"] == c["id"],
                                                           "completion_rate"].iloc[0]),
                        "KM median total_time": fmt(summary.loc[
                            summary["condition"] == c["id"], "total_time_km_median"].iloc[0])
                        or "not reached"} for c in censored],
                      ["condition", "completion rate", "KM median total_time"]), ""]
    table_rows = []
    for _, r in summary.iterrows():
        row = {k: r[k] for k in plan["grid"]}
        row["n ok"] = f"{r['n_ok']}/{r['n']}"
        for res in results:
            if res == "completion_rate":
                row[res] = f"{fmt(r[res])} [{fmt(r[res + '_ci_low'])}, " \
                           f"{fmt(r[res + '_ci_high'])}]"
            elif res == "total_time" and r["survival"]:
                row[res] = f"KM median {fmt(r['total_time_km_median']) or 'not reached'}"
            else:
                row[res] = f"{fmt(r[res + '_mean'])} [{fmt(r[res + '_ci_low'])}, " \
                           f"{fmt(r[res + '_ci_high'])}]"
        table_rows.append(row)
    lines += ["## Results (mean [95 % interval])", "",
              study_common.markdown_table(table_rows, list(plan["grid"]) + ["n ok"] + results), ""]
    for p in plots:
        lines += [f"![{p}]({p})", ""]
    lines += ["Every run: runs.csv; every condition: summary.csv; survival curves: survival.csv.",
              ""]
    (out / "report.md").write_text("\n".join(lines))
    return [(f"{r.condition}/seed-{r.seed}", r.unmet) for r in unmet.itertuples()]
