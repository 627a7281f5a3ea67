# Faults in the closed loop on the paper's Sec. IV-B scenario (scenarios/grasping_during_locomotion.yaml,
# the same world and task): each variant injects one fault at t = 28.5 s, while the chassis drives at 0.3 m/s
# towards the grasp window (from 31.9 s), and the files say what the loop saw and did (docs/closed_loop.md,
# "Faults"). `emma run robots/raigor_ur5e/manifest.yaml scenarios/faults/faults_during_grasping.yaml
# -o out/faults`, or `--variant NAME` for one. Most variants stop by design: scenarios/faults/ holds such
# runs, apart from the scenarios every shipped robot must succeed at.
name: faults during grasping
description: Sec. IV-B with one fault per variant at t = 28.5 s
robot: ../../robots/raigor_ur5e/manifest.yaml
seed: 2
world:
  resolution: 0.05
  bounds: {min: [-7.0, -7.0, -0.1], max: [7.5, 7.0, 1.6]}
  obstacles:
    # Its near edge at x = 6.17 m leaves the hull (0.44 m half width) 0.23 m, above eps_bd = 0.2 m; its top
    # at 0.49 m, 0.23 m below the grasp's tool0 (docs/worlds.md, grasp targets).
    - {type: box, name: platform, position: [6.47, 0.0, 0.245], size: [0.6, 0.8, 0.49]}
task:
  base_path:
    circle: {centre: [0.0, 0.0], radius: 5.5, step: 0.1, start_deg: -90, sweep_deg: 180}
  # Elbow-up (ur_ik: shoulder left, elbow up), EE 0.6 m right of the chassis at 0.8 m, gripper down.
  arm_posture: [1.957, -1.821, -1.46, -1.431, 1.571, -2.756]
  v_max: 0.3
  omega_max: 0.5
  hold_last: true
  fixed_poses:
    # Top-down grasp of the can at the platform's edge (x = 6.2 m), tool0 0.23 m above the top,
    # held over 7 waypoints (0.6 m of base travel) around the circle's point (5.5, 0). The can is 0.7 m
    # from the circle: at 0.8 m the reach bound (0.85 m) left a base that cannot slide sideways only
    # +-0.29 m along its path, and the optimum stood still over the window.
    - {position: [6.2, 0.0, 0.72], rpy: [3.14159265, 0.0, 0.0], first: 83, last: 89}
execution:
  variants:
    - {name: healthy, faults: []}
    - {name: mocap_dropout_0.2s, faults: [{kind: mocap_dropout, at_s: 28.5, duration_s: 0.2}]}
    - {name: measurement_burst_0.1s, faults: [{kind: measurement_burst, at_s: 28.5, duration_s: 0.1}]}
    - {name: mocap_dropout_1s, faults: [{kind: mocap_dropout, at_s: 28.5, duration_s: 1.0}]}
    - {name: chassis_stall_0.5s, faults: [{kind: chassis_stall, at_s: 28.5, duration_s: 0.5}]}
    - {name: servo_stuck_shoulder, faults: [{kind: servo_stuck, at_s: 28.5, joint: 1}]}
    - {name: servo_stuck_elbow, faults: [{kind: servo_stuck, at_s: 28.5, joint: 3}]}
    - {name: sensor_nan_base_pose, faults: [{kind: sensor_nan, at_s: 28.5, signal: base_pose}]}
    - {name: sensor_nan_joints, faults: [{kind: sensor_nan, at_s: 28.5, signal: joints}]}
