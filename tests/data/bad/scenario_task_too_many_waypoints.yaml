# expect: line=6 field=task.base_path.line.step message=the path would have 1000001 waypoints, over 100000: use a larger step
name: a step far too fine for the path
robot: ../../../robots/raigor_ur5e/manifest.yaml
task:
  base_path:
    line: {from: [0, 0], to: [1000, 0], step: 0.001}
  arm_posture: [0.0, -1.57, 1.57, 0.0, 1.57, 0.0]
