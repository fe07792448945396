# Fig. 9(c): cases 1-3 (one configuration 100 s, the other two 1 s), 150 runs per heuristic and case.
# Run by scripts/reproduce_paper.sh (docs/paper-results.md), which may scale the seeds.
name: paper-fig9c
command: assemble
seeds: 150
fixed: {shape: hand, samples: 40, sites: 4, preset: paper}
grid:
  rates: [case1, case2, case3]
  heuristic: [quickest, most, random]
results: [time_per_cube, completion_rate]
