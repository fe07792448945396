# The same on a larger shape: the solid stepped pyramid (2,300 cubes).
#   scripts/sweep.sh experiments/swarm-robots-pyramid.yaml --jobs 2    (figures in docs/swarm-results.md)
name: swarm-robots-pyramid
command: swarm
seeds: 10
fixed:
  shape: pyramid
grid:
  robots: [1, 10, 100, 1000]
results: [total_time, time_per_cube, robot_utilisation, completion_rate]
require: {dead_states: 0, invalid_placements: 0}
