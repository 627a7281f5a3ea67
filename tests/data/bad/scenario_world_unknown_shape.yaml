# expect: line=8 field=world.obstacles[0].type message=unknown obstacle type 'cilinder' (box, cylinder, sphere, plane) - did you mean 'cylinder'?
name: bad world
robot: ../../../robots/raigor_ur5e/manifest.yaml
world:
  resolution: 0.05
  bounds: {min: [0, 0, 0], max: [2, 2, 1]}
  obstacles:
    - {type: cilinder, radius: 0.1, length: 0.3}
