# expect: line=8 field=world.terrain.file message=cannot open terrain file '/dev/zero'
name: a terrain file that is a device, which reads forever
robot: ../../../robots/raigor_ur5e/manifest.yaml
world:
  resolution: 0.05
  bounds: {min: [0, 0, 0], max: [2, 2, 1]}
  terrain:
    file: /dev/zero
    origin: [0, 0]
    resolution: 0.1
