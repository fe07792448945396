# Completion time, time per cube and robot utilisation against robot count on the hand (619
# cubes), with the default (waiting) controller.
#   scripts/sweep.sh experiments/swarm-robots.yaml --jobs 2    (figures in docs/swarm-results.md)
name: swarm-robots
command: swarm
seeds: 10
fixed:
  shape: hand
grid:
  robots: [1, 3, 10, 30, 100, 300, 1000]
results: [total_time, time_per_cube, robot_utilisation, completion_rate]
require: {dead_states: 0, invalid_placements: 0}
