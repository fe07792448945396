#!/usr/bin/env bash
# The fluidic study (docs/fluidic.md): Fig. 8 in simulation, the paper's arrival model tested
# against whole assemblies by physics, and the heuristics under physics; in out/fluidic-study/,
# its tables written into docs/fluidic.md.
#   scripts/fluidic_study.sh [flags of scripts/fluidic_study.py: --shape disk --seeds 20 --trials 50]
exec "$(dirname "$0")/study.sh" fluidic_study "$@"
