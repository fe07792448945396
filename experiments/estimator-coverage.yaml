# How often the 95 % intervals of the time left hold the truth (docs/estimator.md): the paper's
# (section 6.5, stages.csv gamma_low..gamma_high) and the calibrated one (calibrated_low..high),
# with the experimental rates and the test cases 1-3, on three shapes, 200 seeds each
# (600 runs per rate set).
#   scripts/sweep.sh experiments/estimator-coverage.yaml --jobs 2
#   scripts/estimator_coverage.py out/sweeps/estimator-coverage
name: estimator-coverage
command: assemble
seeds: 200
fixed:
  calibrated-estimate: true
grid:
  rates: [experimental, case1, case2, case3]
  shape: [arch, vault, wall]
results: [estimate_coverage.gamma, estimate_coverage.calibrated,
          estimate_coverage.mean_relative_error, estimate_coverage.calibrated_mean_relative_error]
require: {complete: true}
