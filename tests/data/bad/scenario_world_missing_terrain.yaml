# expect: line=8 field=world.terrain.file message=cannot open terrain file
name: bad world
robot: ../../../robots/raigor_ur5e/manifest.yaml
world:
  resolution: 0.05
  bounds: {min: [0, 0, 0], max: [2, 2, 1]}
  terrain:
    {origin: [0, 0], resolution: 0.1, file: nowhere.csv}
