# Replanning mid-run (the warm start of a running robot): the task and world of
# inspection_during_locomotion.yaml (paper Sec. IV-C), with the chassis drive held at rest for 5 s from
# t = 47 s (tracks blocked, an operator's pause), shortly before the second viewpoint (waypoints 60-62).
# The reference runs on meanwhile. With replan_drift_m 0.05 the run replans from the measured state each
# time the chassis is more than 5 cm from the reference's base position (at most once a second) and holds
# every viewpoint; with replan_drift_m 0 it tracks the old reference, the chassis sprints after it at the
# MPC's 0.6 m/s, and F3B's joint-error guard stops the run at the viewpoint (docs/closed_loop.md).
name: inspection with a chassis stall
description: Sec. IV-C with the chassis held 5 s before its second viewpoint; replans on drift
robot: ../../robots/raigor_ur5e/manifest.yaml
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
execution:
  chassis_stall: {at_s: 47.0, duration_s: 5.0}
  replan_drift_m: 0.05     # m; 0: never replan
  replan_interval_s: 1.0   # s between replans at most
