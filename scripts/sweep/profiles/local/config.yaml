# scripts/sweep.sh --profile local (the default): the runs as processes on this machine,
# --jobs J at a time.
keep-going: true
rerun-incomplete: true
rerun-triggers: mtime
printshellcmds: false
