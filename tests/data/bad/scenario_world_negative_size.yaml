# expect: line=8 field=world.obstacles[0].size message=box sizes must be > 0 m
name: bad world
robot: ../../../robots/raigor_ur5e/manifest.yaml
world:
  resolution: 0.05
  bounds: {min: [0, 0, 0], max: [2, 2, 1]}
  obstacles:
    - {type: box, position: [1, 1, 0.5], size: [0.2, -0.1, 0.3]}
