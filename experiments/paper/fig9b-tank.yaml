# Fig. 9(b) with the rates the Box2D tank measured (swarmbuild tank --trials 50 --seed 1: rates.json;
# Run by scripts/reproduce_paper.sh (docs/paper-results.md), which may scale the seeds.
# the script puts its own rates.json in place of the path below).
name: paper-fig9b-tank
command: assemble
seeds: 150
fixed: {shape: hand, samples: 40, sites: 4, rates: out/paper/tank/rates.json, preset: paper}
grid:
  heuristic: [quickest, most, random]
results: [time_per_cube, completion_rate]
