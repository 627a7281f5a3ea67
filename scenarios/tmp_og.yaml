# Paper Sec. IV-A, obstacle-aware grasping: the base drives the straight line (1, 0) -> (9.5, 0) in 0.1 m
# steps with the arm uniformly elbow-down, carrying the EE low on its left. A solid platform stands just
# left of the line ahead of the start; the can on it is grasped with the EE held at the grasp pose over a
# window of waypoints while the base keeps moving. Driving the initial path as is sweeps the arm through the
# platform. Values the paper leaves out (platform size and height, grasp pose, window) are chosen here.
name: obstacle-aware grasping
description: Sec. IV-A - straight line, elbow-down start, platform with a can beside the path
robot: ../robots/raigor_ur5e/manifest.yaml
seed: 1
plugins:
  manipulability: {shoulder: [0.0, 0.0, 0.5425]}
  workspace: {shoulder: [0.0, 0.0, 0.5425]}
  reach: {shoulder: [0.0, 0.0, 0.5425]}
world:
  resolution: 0.05
  bounds: {min: [-0.5, -2.0, -0.1], max: [11.0, 2.5, 1.6]}
  obstacles:
    # 0.8 x 0.7 m, 0.5 m high; its near edge 0.75 m left of the line (0.31 m beyond the chassis' side).
    - {type: box, name: platform, position: [3.6, 1.1, 0.25], size: [0.8, 0.7, 0.5]}
task:
  base_path:
    line: {from: [1.0, 0.0], to: [9.5, 0.0], step: 0.1}
  # Elbow-down (ur_ik: shoulder left, elbow down), EE 0.75 m left of the chassis at 0.55 m, gripper down.
  arm_posture: [-1.526, 2.692, 1.288, -2.409, 1.571, 0.045]
  v_max: 0.3         # m/s (paper Sec. V-A)
  omega_max: 0.5     # rad/s
  hold_last: true
  fixed_poses:
    # Top-down grasp of the can (radius 0.033 m, 0.12 m tall) standing 0.1 m inside the platform's edge:
    # gripper frame 0.12 m above the platform's top, held while the base passes x = 2.9 .. 3.3 m.
    - {position: [3.6, 0.85, 0.62], rpy: [3.14159265, 0.0, 0.0], first: 19, last: 23}
