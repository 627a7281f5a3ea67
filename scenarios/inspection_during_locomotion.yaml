# Paper Sec. IV-C, environment inspection during locomotion: the base drives the straight line (0, 0) ->
# (15, 0) in 0.1 m steps (151 waypoints) with the arm uniformly elbow-up; the camera (the EE frame, its z
# axis the optical axis) is held at four viewpoints, two on each side of the path, each over three
# waypoints while the base keeps moving. Viewpoints and the side walls are chosen here (the paper shows them
# only in Fig. 8c).
name: inspection during locomotion
description: Sec. IV-C - 15 m line, elbow-up, four viewpoints on both sides held while driving
robot: ../robots/raigor_ur5e/manifest.yaml
seed: 3
world:
  resolution: 0.05
  bounds: {min: [-1.0, -2.5, -0.1], max: [16.0, 2.5, 2.0]}
  obstacles:
    - {type: box, name: left_wall, position: [7.5, 1.9, 0.9], size: [15.0, 0.2, 1.8]}
    - {type: box, name: right_wall, position: [7.5, -1.9, 0.9], size: [15.0, 0.2, 1.8]}
task:
  base_path:
    line: {from: [0.0, 0.0], to: [15.0, 0.0], step: 0.1}
  # Elbow-up (ur_ik: shoulder left, elbow up), EE 0.6 m right of the chassis at 0.8 m, gripper down.
  arm_posture: [1.957, -1.821, -1.46, -1.431, 1.571, -2.756]
  v_max: 0.3
  omega_max: 0.5
  hold_last: true
  fixed_poses:
    # Camera 0.6 m beside the line at 0.9 m, looking at the wall on its side (z axis along +y or -y).
    - {position: [3.4, 0.6, 0.9], rpy: [-1.5707963, 0.0, 0.0], first: 30, last: 32}
    - {position: [6.4, -0.6, 0.9], rpy: [1.5707963, 0.0, 0.0], first: 60, last: 62}
    - {position: [9.4, 0.6, 0.9], rpy: [-1.5707963, 0.0, 0.0], first: 90, last: 92}
    - {position: [12.4, -0.6, 0.9], rpy: [1.5707963, 0.0, 0.0], first: 120, last: 122}
