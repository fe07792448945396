# Fig. 12 and section 6.5: the time-remaining estimate and its two 95 % intervals, 120 runs.
# Run by scripts/reproduce_paper.sh (docs/paper-results.md), which may scale the seeds.
name: paper-fig12
command: assemble
seeds: 120
fixed: {shape: hand, samples: 40, sites: 4, heuristic: quickest, rates: experimental, preset: paper}
results: [time_per_cube, estimate_coverage.normal, estimate_coverage.gamma]
