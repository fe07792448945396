#!/usr/bin/env bash
# The first results a swarm user wants: completion time against robot count (1 ... 300) and
# failure rate, over seeds, as a table and a plot in out/swarm-study/.
#   scripts/swarm_study.sh [flags of scripts/swarm_study.py, e.g. --shape wall --seeds 5]
exec "$(dirname "$0")/study.sh" swarm_study "$@"
