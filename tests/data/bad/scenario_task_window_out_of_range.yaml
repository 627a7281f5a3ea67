# expect: line=11 field=task.fixed_poses[0].last message=must be in first..20
name: window past the path
robot: ../../../robots/raigor_ur5e/manifest.yaml
task:
  base_path:
    line: {from: [0.0, 0.0], to: [2.0, 0.0], step: 0.1}
  arm_posture: [1.957, -1.821, -1.46, -1.431, 1.571, -2.756]
  fixed_poses:
    - position: [1.0, 0.5, 0.8]
      rpy: [3.14159265, 0.0, 0.0]
      last: 40
      first: 5
