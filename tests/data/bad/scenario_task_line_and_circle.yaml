# expect: line=7 field=task.base_path message=give exactly one of line or circle
name: two base paths
robot: ../../../robots/raigor_ur5e/manifest.yaml
task:
  arm_posture: [1.957, -1.821, -1.46, -1.431, 1.571, -2.756]
  base_path:
    line: {from: [0.0, 0.0], to: [2.0, 0.0], step: 0.1}
    circle: {centre: [0.0, 0.0], radius: 5.5, step: 0.1}
