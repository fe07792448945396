# Fig. 9(b): the hand, S = 40, N = 4, the experimental rates (placeholders), 150 runs per heuristic, the paper's preset.
# Run by scripts/reproduce_paper.sh (docs/paper-results.md), which may scale the seeds.
name: paper-fig9b
command: assemble
seeds: 150
fixed: {shape: hand, samples: 40, sites: 4, rates: experimental, preset: paper}
grid:
  heuristic: [quickest, most, random]
results: [time_per_cube, completion_rate]
