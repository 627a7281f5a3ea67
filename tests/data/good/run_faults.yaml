# A short ablation-style hold (5 s of yaw swing) through a motion-capture dropout of 0.2 s and a burst of
# measurements held back 0.1 s, then a servo that stops following: the loop bridges the first two and brings
# the robot to rest at the third; the files say so (tests/execution/test_fault_parsing.cpp).
name: faults
robot: ../../../robots/raigor_ur5e/manifest.yaml
seed: 1
world:
  resolution: 0.05
  bounds: {min: [-2.0, -2.0, -0.1], max: [2.0, 2.0, 1.5]}
  obstacles:
    - {type: box, name: crate, position: [1.6, 0.0, 0.3], size: [0.3, 0.3, 0.6]}
execution:
  reference: swing
  swing: {base: [0.0, 0.0, 0.0], arm_posture: [0.0, -1.2, 1.6, -0.4, 1.5708, 0.0], duration_s: 5.0}
  settle_s: 0.0
  measurement_timeout_s: 0.4
  faults:
    - {kind: mocap_dropout, at_s: 0.5, duration_s: 0.2}
    - {kind: measurement_burst, at_s: 1.0, duration_s: 0.1}
    - {kind: servo_stuck, at_s: 1.5, joint: 1}
  chassis_stall: {at_s: 0.2, duration_s: 0.1}
