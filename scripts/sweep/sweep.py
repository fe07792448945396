#!/usr/bin/env python3
"""Runs an experiment file: every (condition, seed) a swarmbuild run, on Snakemake.

    sweep.py EXPERIMENT.yaml [--out DIR] [--jobs J] [--profile local|slurm|PATH] [--dry-run]
             [--binary PATH]

Checks the file first (exit 2, nothing run, on any problem), writes DIR/plan.json, runs the
runs that are missing or failed (Snakemake; --jobs at a time), prints progress, then writes
DIR/runs.csv, DIR/summary.csv, DIR/survival.csv, DIR/report.md and the plots. Exit 0 when every
run is done and passed its checks, 1 when some failed, 2 for a bad file or flags. See
docs/experiments.md.
"""
import argparse
import fcntl
import json
import os
import shutil
import socket
import subprocess
import sys
import threading
import time
from pathlib import Path

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE))
sys.path.insert(0, str(HERE.parent))
import experiment  # noqa: E402


def read_status(out, run_id):
    """The run's status file as a dict, or None (not run, or not finished)."""
    path = out / "runs" / f"{run_id}.status.json"
    try:
        status = json.loads(path.read_text())
    except (OSError, ValueError):
        return None
    return status if isinstance(status, dict) and "status" in status else None


def status_of(out, run_id):
    """"ok", "failed" or None (not run, or not finished)."""
    status = read_status(out, run_id)
    return status["status"] if status else None


def counts(out, run_ids):
    done = failed = 0
    for r in run_ids:
        s = status_of(out, r)
        done += s == "ok"
        failed += s == "failed"
    return done, failed


def duration(seconds):
    seconds = int(round(seconds))
    if seconds < 60:
        return f"{seconds} s"
    if seconds < 3600:
        return f"{seconds // 60} min {seconds % 60:02d} s"
    return f"{seconds // 3600} h {seconds % 3600 // 60:02d} min"


def wall_of(status):
    """A finished run's wall_seconds, or None where its status file has none."""
    wall = status.get("wall_seconds") if status else None
    return float(wall) if isinstance(wall, (int, float)) else None


class Progress(threading.Thread):
    """Prints "done, failed, left" and an estimate of the time left whenever a run finishes.
    The estimate: each run left takes as long as the finished runs of its condition (of all
    finished runs, if none of its condition has finished; a run's time, wall_seconds, holds its
    checks), at the pace this call has kept: its wall time per second of the runs it finished,
    which counts the parallel jobs and the engine's overhead."""

    def __init__(self, out, run_ids, interval=2.0):
        super().__init__(daemon=True)
        self.out, self.run_ids, self.interval = out, run_ids, interval
        self.stop = threading.Event()
        self.start_done = {r for r in run_ids if read_status(out, r)}
        self.start_time = time.time()
        self.last = None

    def eta(self, statuses):
        """Seconds left, from {run id: status dict or None}; None before this call finished one."""
        walls = {r: w for r, s in statuses.items() if (w := wall_of(s)) is not None}
        now = sum(w for r, w in walls.items() if r not in self.start_done)
        if now <= 0:
            return None
        by_condition = {}
        for r, w in walls.items():
            by_condition.setdefault(r.split("/")[0], []).append(w)
        overall = sum(walls.values()) / len(walls)
        work = 0.0
        for r in (r for r, s in statuses.items() if s is None):
            same = by_condition.get(r.split("/")[0])
            work += sum(same) / len(same) if same else overall
        return work * (time.time() - self.start_time) / now

    def line(self):
        # Each status file read once per line.
        statuses = {r: read_status(self.out, r) for r in self.run_ids}
        done = sum(1 for s in statuses.values() if s and s["status"] == "ok")
        failed = sum(1 for s in statuses.values() if s and s["status"] == "failed")
        left = len(self.run_ids) - done - failed
        eta = "unknown"
        if left == 0:
            eta = "0 s"
        else:
            seconds = self.eta(statuses)
            if seconds is not None:
                eta = "about " + duration(seconds)
        return (done, failed, left), (f"sweep: {done} done, {failed} failed, {left} left "
                                      f"of {len(self.run_ids)}; time left: {eta}")

    def report(self, force=False):
        key, text = self.line()
        if force or key != self.last:
            print(text, flush=True)
            self.last = key

    def run(self):
        while not self.stop.wait(self.interval):
            self.report()


def profile_dir(name):
    if name in ("local", "slurm"):
        return HERE / "profiles" / name
    path = Path(name)
    if not (path / "config.yaml").is_file():
        raise experiment.ExperimentError(
            f"--profile {name}: expected local, slurm or a folder holding a Snakemake "
            "config.yaml")
    return path.resolve()


def write_plan(out, exp, binary, threads):
    runs = {}
    for c in exp["conditions"]:
        for seed in exp["seeds"]:
            runs[f"{c['id']}/seed-{seed}"] = {
                "condition": c["id"], "seed": seed,
                "argv": [exp["command"]] + c["words"] + ["--seed", str(seed)]}
    plan = {"name": exp["name"], "file": exp["file"], "command": exp["command"],
            "binary": binary, "threads": threads,
            "seeds": exp["seeds"], "fixed": exp["fixed"], "grid": exp["grid"],
            "results": exp["results"], "require": exp["require"],
            "conditions": exp["conditions"], "runs": runs}
    out.mkdir(parents=True, exist_ok=True)
    tmp = out / "plan.json.tmp"
    tmp.write_text(json.dumps(plan, indent=1) + "\n")
    os.replace(tmp, out / "plan.json")
    return plan


HELD = []  # the open lock files: a lock lasts as long as its file stays open


def hold_folder(out):
    """Takes DIR/sweep.lock until this process ends; raises ExperimentError if another sweep
    holds it. Two sweeps on one folder would run the same runs at once and write
    each other's results. The lock is the kernel's (flock), so it goes with the process, even one
    killed with SIGKILL, and leaves nothing stale behind."""
    out.mkdir(parents=True, exist_ok=True)
    f = open(out / "sweep.lock", "a+")
    try:
        fcntl.flock(f, fcntl.LOCK_EX | fcntl.LOCK_NB)
    except BlockingIOError:
        f.seek(0)
        holder = f.read().strip() or "another process"
        f.close()
        raise experiment.ExperimentError(
            f"{out}: another sweep is using this folder ({holder}); wait for it to end, "
            "or give another --out") from None
    f.seek(0)
    f.truncate()
    f.write(f"pid {os.getpid()} on {socket.gethostname()} since "
            f"{time.strftime('%Y-%m-%dT%H:%M:%SZ', time.gmtime())}\n")
    f.flush()
    HELD.append(f)


def main():
    p = argparse.ArgumentParser(description=__doc__,
                                formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("experiment")
    p.add_argument("--out", help="the sweep's directory (default: out/sweeps/NAME)")
    p.add_argument("--jobs", type=int, default=1, help="runs at a time (default 1)")
    p.add_argument("--profile", default="local", help="local, slurm, or a profile folder")
    p.add_argument("--dry-run", action="store_true", help="list what would run; run nothing")
    p.add_argument("--binary", default="build/bin/swarmbuild")
    p.add_argument("--threads", type=int, default=1,
                   help="sampling threads per run (0: the CPUs the job may use)")
    a = p.parse_args()
    try:
        if a.jobs < 1:
            raise experiment.ExperimentError(f"--jobs {a.jobs}: expected at least 1")
        if a.threads < 0:
            raise experiment.ExperimentError(f"--threads {a.threads}: expected 0 or more")
        binary = shutil.which(a.binary) if os.sep not in a.binary else a.binary
        if not binary or not os.access(binary, os.X_OK):
            raise experiment.ExperimentError(
                f"--binary {a.binary}: not an executable (build first: scripts/build.sh)")
        binary = str(Path(binary).resolve())
        profile = profile_dir(a.profile)
        exp = experiment.load(a.experiment, binary)
    except experiment.ExperimentError as e:
        print(f"sweep: error: {e}", file=sys.stderr)
        return 2

    out = Path(a.out or f"out/sweeps/{exp['name']}").resolve()
    try:
        hold_folder(out)
    except experiment.ExperimentError as e:
        print(f"sweep: error: {e}", file=sys.stderr)
        return 2
    plan = write_plan(out, exp, binary, a.threads)
    run_ids = list(plan["runs"])
    # A failed run is run again: its status goes, so Snakemake sees its output missing.
    retried = 0
    for r in run_ids:
        if status_of(out, r) == "failed":
            (out / "runs" / f"{r}.status.json").unlink()
            retried += 1
    todo = [r for r in run_ids if status_of(out, r) is None]
    print(f"sweep: {exp['name']}: {len(exp['conditions'])} conditions x {len(exp['seeds'])} "
          f"seeds = {len(run_ids)} runs of `swarmbuild {exp['command']}`; {len(todo)} to run"
          + (f" ({retried} failed before)" if retried else "") + f"; in {out}", flush=True)
    if a.dry_run:
        for r in todo:
            print(f"would run {r}: swarmbuild " + " ".join(plan["runs"][r]["argv"]))
        return 0

    snakemake = shutil.which("snakemake")
    if snakemake is None:
        print("sweep: error: snakemake is not installed (scripts/install_deps.sh installs it)",
              file=sys.stderr)
        return 2
    (out / "slurm-logs").mkdir(exist_ok=True)
    cmd = [sys.executable, "-m", "snakemake", "--snakefile", str(HERE / "Snakefile"),
           "--directory", str(out), "--config", f"plan={out / 'plan.json'}",
           "--profile", str(profile), "--jobs", str(a.jobs), "--nolock"]
    if todo:
        progress = Progress(out, run_ids)
        progress.report(force=True)
        progress.start()
        with open(out / "snakemake.log", "a") as log:
            log.write(f"\n# {time.strftime('%Y-%m-%dT%H:%M:%SZ', time.gmtime())}: "
                      f"{' '.join(cmd)}\n")
            log.flush()
            engine = subprocess.run(cmd, stdout=log, stderr=subprocess.STDOUT, cwd=out)
        progress.stop.set()
        progress.join()
        progress.report()
        if engine.returncode != 0:
            tail = (out / "snakemake.log").read_text().splitlines()[-15:]
            print("sweep: Snakemake exited {}; the end of {}:\n  {}".format(
                engine.returncode, out / "snakemake.log", "\n  ".join(tail)), file=sys.stderr)
    import report  # pandas, SciPy, statsmodels: loaded only when there are results to write
    unmet = report.write(out, plan)
    print(f"sweep: results: {out / 'runs.csv'}, {out / 'summary.csv'}, {out / 'report.md'}")
    for run_id, what in unmet:
        print(f"sweep: REQUIREMENT NOT MET by {run_id}: {what}", file=sys.stderr)
    done, failed = counts(out, run_ids)
    for r in run_ids:
        if status_of(out, r) == "failed":
            reason = json.loads((out / "runs" / f"{r}.status.json").read_text())["reason"]
            print(f"sweep: FAILED {r}: {reason}", file=sys.stderr)
    return 0 if done == len(run_ids) and not unmet else 1


if __name__ == "__main__":
    sys.exit(main())
