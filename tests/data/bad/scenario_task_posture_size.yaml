# expect: line=7 field=task.arm_posture message=has 5 joints; the robot's arm has 6
name: five joints for a six-joint arm
robot: ../../../robots/raigor_ur5e/manifest.yaml
task:
  base_path:
    line: {from: [0.0, 0.0], to: [2.0, 0.0], step: 0.1}
  arm_posture: [1.957, -1.821, -1.46, -1.431, 1.571]
