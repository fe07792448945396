# Fig. 11(b, c): N = 2 sites with S = 10 N = 20 samples, quickest and random, both rate sets, 50 runs.
# Run by scripts/reproduce_paper.sh (docs/paper-results.md), which may scale the seeds.
name: paper-fig11bc-n02
command: assemble
seeds: 50
fixed: {shape: hand, sites: 2, samples: 20, preset: paper}
grid:
  heuristic: [quickest, random]
  rates: [experimental, case2]
results: [time_per_cube, completion_rate]
