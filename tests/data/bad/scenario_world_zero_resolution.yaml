# expect: line=5 field=world.resolution message=resolution must be > 0 m, found 0
name: bad world
robot: ../../../robots/raigor_ur5e/manifest.yaml
world:
  resolution: 0
  bounds: {min: [0, 0, 0], max: [2, 2, 1]}
