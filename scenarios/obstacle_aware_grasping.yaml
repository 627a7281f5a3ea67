# Paper Sec. IV-A, obstacle-aware grasping: the base drives the straight line (1, 0) -> (9.5, 0) in 0.1 m
# steps with the arm uniformly elbow-down, carrying the EE on its left at 0.85 m. Ahead, beside the line,
# stands a platform whose top (0.52-0.62 m, 10 cm thick) overhangs the path's left side; a can stands on it.
# The can is grasped from above with the EE held at the grasp pose over a window of waypoints while the base
# keeps moving. Driving the initial path as is sweeps the elbow-down forearm through the platform's top;
# near the can only elbow-up branches are safe. Values the paper leaves out (platform size and height, grasp
# pose, window) are chosen here.
name: obstacle-aware grasping
description: Sec. IV-A - straight line, elbow-down start, a platform with a can beside the path
robot: ../robots/raigor_ur5e/manifest.yaml
seed: 1
world:
  resolution: 0.05
  bounds: {min: [-0.5, -2.0, -0.1], max: [11.0, 2.5, 1.6]}
  obstacles:
    # The top: x 3.2-4.0 m, y 0.45-1.25 m (its near edge 0.45 m left of the line, above the track's outer
    # edge at 0.44 m), z 0.52-0.62 m; the chassis (0.38 m tall) passes beside and below it.
    - {type: box, name: platform, position: [3.6, 0.85, 0.57], size: [0.8, 0.8, 0.1]}
task:
  base_path:
    line: {from: [1.0, 0.0], to: [9.5, 0.0], step: 0.1}
  # Elbow-down (ur_ik: shoulder left, elbow down), EE at (0.35, 0.7, 0.85) m in the chassis frame, gripper
  # pointing down.
  arm_posture: [-1.523, -3.011, 0.983, -2.684, 1.571, 0.048]
  v_max: 0.3         # m/s (paper Sec. V-A)
  omega_max: 0.5     # rad/s
  hold_last: true
  fixed_poses:
    # Top-down grasp of the can (radius 0.033 m, 0.12 m tall) standing 0.3 m inside the platform's edge:
    # gripper frame 0.12 m above the top, held while the base passes x = 3.1 .. 3.5 m.
    - {position: [3.6, 0.75, 0.74], rpy: [3.14159265, 0.0, 0.0], first: 21, last: 25}
