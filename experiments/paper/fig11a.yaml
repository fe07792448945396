# Fig. 11(a): S = 10, 20, 40, 60 with N = 4, quickest and random, experimental and case2 rates, 50 runs.
# Run by scripts/reproduce_paper.sh (docs/paper-results.md), which may scale the seeds.
name: paper-fig11a
command: assemble
seeds: 50
fixed: {shape: hand, sites: 4, preset: paper}
grid:
  samples: [10, 20, 40, 60]
  heuristic: [quickest, random]
  rates: [experimental, case2]
results: [time_per_cube, completion_rate]
