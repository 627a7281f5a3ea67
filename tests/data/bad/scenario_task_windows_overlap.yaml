# expect: line=13 field=task.fixed_poses[1] message=waypoints 8..12 overlap the window at line 9 (waypoints 5..10)
name: two fixed poses on the same waypoints
robot: ../../../robots/raigor_ur5e/manifest.yaml
task:
  base_path:
    line: {from: [0.0, 0.0], to: [2.0, 0.0], step: 0.1}
  arm_posture: [1.957, -1.821, -1.46, -1.431, 1.571, -2.756]
  fixed_poses:
    - position: [1.0, 0.5, 0.8]
      rpy: [3.14159265, 0.0, 0.0]
      first: 5
      last: 10
    - position: [1.2, 0.5, 0.8]
      rpy: [3.14159265, 0.0, 0.0]
      first: 8
      last: 12
