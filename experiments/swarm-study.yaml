# The first results a swarm user wants: completion time against robot count and failure rate.
# Robots vanish when they fail (a stalled robot in a target cell would block it for ever).
#   scripts/sweep.sh experiments/swarm-study.yaml --jobs 2     (results in out/sweeps/swarm-study)
name: swarm-study
command: swarm
seeds: 3
fixed:
  shape: hand
  failure-mode: vanish
  controller: nearest                 # the behaviour these figures were measured with
grid:
  robots: [1, 3, 10, 30, 100, 300]
  robot-failure-rate: [0, 0.5, 2]     # failures per robot-hour
results: [total_time, time_per_cube, completion_rate, robots_failed, dead_states]
