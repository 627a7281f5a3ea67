# expect: line=7 field=world.octomap message=cannot open OctoMap file
name: bad world
robot: ../../../robots/raigor_ur5e/manifest.yaml
world:
  resolution: 0.05
  bounds: {min: [0, 0, 0], max: [2, 2, 1]}
  octomap: no_such_map.bt
