#!/usr/bin/env bash
# Robots failing while the swarm builds: runs complete, cubes built and time with 95 % intervals
# on the hand, 100 robots, 0.5 and 2 failures per robot-hour, vanish, stall (rescued) and stall
# (staying), seeds 1-10 (docs/swarm.md's failure table), in out/failure-study/.
#   scripts/failure_study.sh [flags of scripts/failure_study.py, e.g. --seeds 3]
exec "$(dirname "$0")/study.sh" failure_study "$@"
