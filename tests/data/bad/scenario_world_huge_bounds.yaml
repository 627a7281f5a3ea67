# expect: line=5 field=world.resolution message=the grid would have 1.6e+93 cells along one axis, more than an int holds
name: bounds beyond any grid
robot: ../../../robots/raigor_ur5e/manifest.yaml
world:
  resolution: 0.05
  bounds: {min: [-3.0, -3.0, -8e91], max: [3.0, 3.0, 2.0]}
