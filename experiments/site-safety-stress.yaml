# A stress run of the asynchronous protocol: up to 1,000 robots, long delays, heavy loss,
# duplicated messages and failing robots. With joint site safety no run may reach a dead state
# (`require`: the sweep exits 1 and the report lists any run with one; `site-safety: none` in `fixed`
# shows the failure it prevents).
#   scripts/sweep.sh experiments/site-safety-stress.yaml --jobs 2
name: site-safety-stress
command: async
seeds: 5
fixed:
  duplication: 0.1
  robot-failure-rate: 0.5
  site-safety: joint
grid:
  robots: [10, 100, 1000]
  message-delay: [0.5, 5, 30]
  message-loss: [0, 0.3, 0.6]
  shape: [wall, arch, hand]
results: [dead_states, time_per_cube, completion_rate, max_outstanding]
require:
  dead_states: 0
