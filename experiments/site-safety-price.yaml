# The price of joint site safety under the paper's sequential arrival model (S = 40, N = 4):
# time per cube and sites per stage on every built-in shape, with --site-safety none and joint.
#   scripts/sweep.sh experiments/site-safety-price.yaml --jobs 2
name: site-safety-price
command: assemble
seeds: 5
grid:
  shape: [hand, eiffel, arch, cantilever, shell, vault, protrusions, wall]
  site-safety: [none, joint]
results: [time_per_cube, mean_sites_per_stage, completion_rate]
