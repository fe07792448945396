# scripts/sweep.sh --profile slurm: every run is a Slurm batch job (sbatch), --jobs J of them
# queued or running at a time. Needs no Slurm accounting: job states come from squeue and
# scontrol (status.py). Per-job resources: default-resources below (memory in MB, time in
# minutes; Snakemake fills them into the sbatch line). For a partition, an account or a QOS of
# your cluster, edit the sbatch line in a copy of this folder (see docs/experiments.md).
cluster: >-
  sbatch --parsable --job-name=swarmbuild-{rule}
  --cpus-per-task={threads} --mem={resources.mem_mb} --time={resources.runtime}
  --output=slurm-logs/%j.out
default-resources:
  - mem_mb=2000
  - runtime=60
cluster-status: status.py
cluster-cancel: scancel
keep-going: true
rerun-incomplete: true
rerun-triggers: mtime
printshellcmds: false
latency-wait: 30
max-status-checks-per-second: 5
max-jobs-per-second: 10
