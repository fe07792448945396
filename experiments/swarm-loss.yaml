# Message loss: a cache misses a site set (message-loss) and a placement report or its
# acknowledgement is lost (report-loss), 100 robots on the hand.
#   scripts/sweep.sh experiments/swarm-loss.yaml --jobs 2    (figures in docs/swarm-results.md)
name: swarm-loss
command: swarm
seeds: 10
fixed:
  shape: hand
  robots: 100
grid:
  message-loss: [0, 0.3]
  report-loss: [0, 0.3]
results: [total_time, time_per_cube, messages_lost, completion_rate]
require: {dead_states: 0, invalid_placements: 0}
