# Whole planar assemblies by physics (docs/fluidic.md): the supply of free modules in the tank.
name: fluidic-modules
command: fluidic
seeds: 3
fixed:
  shape: frame_post
grid:
  modules: [5, 10, 20, 40]
