# expect: line=8 field=task.vmax message=v_max
name: misspelt speed limit
robot: ../../../robots/raigor_ur5e/manifest.yaml
task:
  base_path:
    line: {from: [0.0, 0.0], to: [2.0, 0.0], step: 0.1}
  arm_posture: [1.957, -1.821, -1.46, -1.431, 1.571, -2.756]
  vmax: 0.3
