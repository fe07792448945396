# Fig. 11(b, c): N = 4 sites with S = 10 N = 40 samples, quickest and random, both rate sets, 50 runs.
# Run by scripts/reproduce_paper.sh (docs/paper-results.md), which may scale the seeds.
name: paper-fig11bc-n04
command: assemble
seeds: 50
fixed: {shape: hand, sites: 4, samples: 40, preset: paper}
grid:
  heuristic: [quickest, random]
  rates: [experimental, case2]
results: [time_per_cube, completion_rate]
