# Message delay: the mean delay of a site set to each cache (message-delay) and of a report or
# acknowledgement (report-delay), seconds, 100 robots on the hand.
#   scripts/sweep.sh experiments/swarm-delay.yaml --jobs 2    (figures in docs/swarm-results.md)
name: swarm-delay
command: swarm
seeds: 10
fixed:
  shape: hand
  robots: 100
grid:
  message-delay: [0.5, 10]
  report-delay: [0.5, 10]
results: [total_time, time_per_cube, completion_rate]
require: {dead_states: 0, invalid_placements: 0}
