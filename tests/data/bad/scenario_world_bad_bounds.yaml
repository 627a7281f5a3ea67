# expect: line=6 field=world.bounds.max message=bounds.max must exceed bounds.min on every axis
name: bad world
robot: ../../../robots/raigor_ur5e/manifest.yaml
world:
  resolution: 0.05
  bounds: {min: [0, 0, 0], max: [2, 0, 1]}
