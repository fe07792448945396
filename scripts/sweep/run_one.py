#!/usr/bin/env python3
"""One run of a sweep (a Snakemake job): the program, then its checks, then its status file.

    run_one.py --plan DIR/plan.json --run CONDITION/seed-S [--threads T]

Runs `swarmbuild COMMAND ... --seed S --out DIR/runs/CONDITION/seed-S --force --quiet` (--force:
whatever a killed earlier try left there is cleared, so the run is always done whole), then
checks it: `swarmbuild replay events.lcm --check` (every logged site set and status re-planned)
and, where the run wrote its target, scripts/verify_run.py (the rules, independently). Last it
writes DIR/runs/CONDITION/seed-S.status.json, atomically: status "ok" or "failed" with the
reason. A run has finished exactly when that file exists. Exits 0 unless it cannot write it.
"""
import argparse
import json
import os
import subprocess
import sys
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent.parent))
import verify_run  # noqa: E402  (the independent rule check)


def last_line(text):
    lines = [ln for ln in text.strip().splitlines() if ln.strip()]
    return lines[-1].strip() if lines else ""


def main():
    p = argparse.ArgumentParser(description=__doc__,
                                formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--plan", required=True)
    p.add_argument("--run", required=True)
    p.add_argument("--threads", type=int, default=1)
    a = p.parse_args()
    plan = json.loads(Path(a.plan).read_text())
    run = plan["runs"][a.run]
    binary = plan["binary"]
    base = Path(a.plan).resolve().parent
    run_dir = base / "runs" / a.run
    status_path = base / "runs" / f"{a.run}.status.json"
    status_path.unlink(missing_ok=True)
    run_dir.parent.mkdir(parents=True, exist_ok=True)

    argv = [binary] + run["argv"] + ["--threads", str(a.threads), "--out", str(run_dir),
                                     "--force", "--quiet"]
    start = time.time()
    proc = subprocess.run(argv, capture_output=True, text=True)
    sys.stdout.write(proc.stdout)
    sys.stderr.write(proc.stderr)
    status = {"run": a.run, "status": "ok", "reason": "", "exit_code": proc.returncode,
              "command_line": argv, "run_dir": str(run_dir), "checks": {}}
    # 0: finished; 3: finished in a dead state (a result, recorded in summary.json).
    if proc.returncode not in (0, 3):
        status["status"] = "failed"
        status["reason"] = (f"swarmbuild exited {proc.returncode}: "
                            f"{last_line(proc.stderr) or last_line(proc.stdout)}")
    elif not (run_dir / "summary.json").is_file():
        status["status"] = "failed"
        status["reason"] = "swarmbuild wrote no summary.json"
    if status["status"] == "ok" and (run_dir / "events.lcm").is_file():
        check = subprocess.run([binary, "replay", str(run_dir / "events.lcm"), "--check",
                                "--threads", str(a.threads)], capture_output=True, text=True)
        status["checks"]["replay"] = "ok" if check.returncode == 0 else "failed"
        if check.returncode != 0:
            status["status"] = "failed"
            status["reason"] = (f"replay --check failed (exit {check.returncode}): "
                                f"{last_line(check.stderr) or last_line(check.stdout)}")
    if status["status"] == "ok" and (run_dir / "target.xyz").is_file():
        problems, _, _, _ = verify_run.verify(run_dir)
        # A broken rule fails the run; a dead final state is a result (summary.json's
        # dead_states says so too), counted here.
        illegal = [p for p in problems if ": dead: " not in p]
        status["checks"]["verify_run"] = "ok" if not illegal else "failed"
        status["checks"]["verify_run_dead"] = len(problems) - len(illegal)
        if illegal:
            status["status"] = "failed"
            status["reason"] = f"verify_run: {len(illegal)} illegal placements, first: {illegal[0]}"
    status["wall_seconds"] = round(time.time() - start, 3)
    status["host"] = os.uname().nodename
    status["slurm_job_id"] = os.environ.get("SLURM_JOB_ID")
    tmp = status_path.with_name(status_path.name + ".tmp")
    tmp.write_text(json.dumps(status, indent=2) + "\n")
    os.replace(tmp, status_path)
    print(f"{a.run}: {status['status']}" + (f": {status['reason']}" if status["reason"] else ""))


if __name__ == "__main__":
    main()
