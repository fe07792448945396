# Robot failures: robots that fail (failures per robot-hour) either vanish or stall where they
# stand, an obstacle carried off after 120 s; failed robots are replaced after 120 s. 100 robots
# on the hand. (docs/swarm.md's failure study adds stalls never rescued, and the depots' doors.)
#   scripts/sweep.sh experiments/swarm-failures.yaml --jobs 2    (figures in docs/swarm-results.md)
name: swarm-failures
command: swarm
seeds: 10
fixed:
  shape: hand
  robots: 100
  replace-after: 120
  rescue-after: 120
grid:
  robot-failure-rate: [0, 0.5, 2]
  failure-mode: [vanish, stall]
results: [total_time, time_per_cube, robots_failed, robots_rescued, completion_rate]
require: {dead_states: 0, invalid_placements: 0}
