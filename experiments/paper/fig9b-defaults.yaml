# Fig. 9(b) with our defaults (joint site safety, the 3-D world's reachability) instead of the preset.
# Run by scripts/reproduce_paper.sh (docs/paper-results.md), which may scale the seeds.
name: paper-fig9b-defaults
command: assemble
seeds: 150
fixed: {shape: hand, samples: 40, sites: 4, rates: experimental, preset: none}
grid:
  heuristic: [quickest, most, random]
results: [time_per_cube, completion_rate]
