#!/usr/bin/env bash
# The robot controllers side by side: mean completion time with 95 % intervals on the hand,
# 30 and 100 robots, seeds 1-5 (docs/swarm.md's table), in out/controller-study/.
#   scripts/controller_study.sh [flags of scripts/controller_study.py, e.g. --robots 10,30]
exec "$(dirname "$0")/study.sh" controller_study "$@"
