# expect: line=10 field=task.base_path message=passes through obstacle 'wall'
name: a base path straight through a wall
robot: ../../../robots/raigor_ur5e/manifest.yaml
world:
  resolution: 0.1
  bounds: {min: [-1.0, -2.0, -0.1], max: [6.0, 2.0, 2.0]}
  obstacles:
    - {type: box, name: wall, position: [3.0, 0.0, 1.0], size: [0.2, 4.0, 2.0]}
task:
  base_path:
    line: {from: [0.0, 0.0], to: [5.0, 0.0], step: 0.1}
  arm_posture: [1.957, -1.821, -1.46, -1.431, 1.571, -2.756]
