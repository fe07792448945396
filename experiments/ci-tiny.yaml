# The sweep CI runs (tests/CMakeLists.txt: sweep_workflow): two conditions, two seeds, seconds.
name: ci-tiny
command: swarm
seeds: 2
fixed:
  shape: wall
grid:
  robots: [3, 10]
