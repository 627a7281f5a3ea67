# expect: line=6 field=task.base_path.line.step message=step must be > 0
name: zero step
robot: ../../../robots/raigor_ur5e/manifest.yaml
task:
  base_path:
    line: {from: [0.0, 0.0], to: [2.0, 0.0], step: 0.0}
  arm_posture: [1.957, -1.821, -1.46, -1.431, 1.571, -2.756]
