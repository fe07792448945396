#!/usr/bin/env bash
# Completion time against robots on the hand (10 to 3,000 robots, seeds 1-10), the waiting and
# nearest controllers, with 95 % intervals and the no-collapse check, in out/scaling-study/.
#   scripts/scaling_study.sh [flags of scripts/scaling_study.py, e.g. --robots 10,100,1000]
exec "$(dirname "$0")/study.sh" scaling_study "$@"
