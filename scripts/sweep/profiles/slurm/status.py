#!/usr/bin/env python3
"""Snakemake's --cluster-status for Slurm without accounting: prints running, success or
failed for the job id it is given, from squeue (queued or running jobs) and scontrol (jobs that
ended in the last MinJobAge seconds). A job neither knows is taken as ended: its output file
decides (Snakemake checks it)."""
import subprocess
import sys

RUNNING = {"PENDING", "CONFIGURING", "RUNNING", "COMPLETING", "SUSPENDED", "REQUEUED",
           "RESIZING", "SIGNALING", "STAGE_OUT", "PREEMPTED", "REQUEUE_HOLD", "REQUEUE_FED"}


def state(job):
    q = subprocess.run(["squeue", "-h", "-j", job, "-o", "%T"], capture_output=True, text=True)
    if q.returncode == 0 and q.stdout.strip():
        return q.stdout.split()[0]
    s = subprocess.run(["scontrol", "show", "job", job], capture_output=True, text=True)
    if s.returncode == 0:
        for word in s.stdout.split():
            if word.startswith("JobState="):
                return word.split("=", 1)[1]
    return "UNKNOWN"


def main():
    st = state(sys.argv[1])
    if st in RUNNING:
        print("running")
    elif st in ("COMPLETED", "UNKNOWN"):
        print("success")
    else:
        print("failed")


if __name__ == "__main__":
    main()
