# Fig. 10: four built-in shapes of other topologies, the expensive configuration 2 (case2), 150 runs.
# Run by scripts/reproduce_paper.sh (docs/paper-results.md), which may scale the seeds.
name: paper-fig10
command: assemble
seeds: 150
fixed: {samples: 40, sites: 4, rates: case2, preset: paper}
grid:
  shape: [eiffel, arch, cantilever, shell]
  heuristic: [quickest, most, random]
results: [time_per_cube, completion_rate]
