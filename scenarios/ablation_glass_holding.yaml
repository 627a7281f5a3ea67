# Paper Sec. V-C, ablation of the isolated holistic control: the chassis swings its yaw in place (peak yaw
# rate 0.2 rad/s, period 10 s) while the arm holds a wine glass level at a fixed pose for 15 s. Four arm
# controllers: F3B-P3 (Table I), F3B-P1 (Kp 1.0), FB-P3 and FB-P1 (feedback only). `emma run` writes one
# folder per variant and table.md, shaped like the paper's Table IV.
# Chosen here (the paper gives only the swing and the duration): the arm posture (EE 0.86 m ahead of the
# chassis centre at 0.69 m, gripper pointing forward so the glass stands upright), the wall 2 m away (so the
# FCL validator has something to report clearance to) and the plant's defaults (docs/closed_loop.md).
name: ablation glass holding
description: Sec. V-C - chassis yaw swing in place, EE holds a glass level for 15 s; F3B/FB at Kp 3 and 1
robot: ../robots/raigor_ur5e/manifest.yaml
seed: 5
# The glass, for the MuJoCo plant (`--plant mujoco`; tracked_plant is kinematic and ignores it): 0.15 kg of
# glass and 0.13 kg of wine held rigidly 0.15 m ahead of the tool, and the wine's first sloshing mode as a
# pendulum (plugins/mujoco_plant/README.md: a bowl of 35 mm radius filled 50 mm deep).
plugins:
  mujoco: {payload_mass: 0.28, payload_com: [0.0, 0.0, 0.15], slosh_mass: 0.06, slosh_length: 0.019}
world:
  resolution: 0.05
  bounds: {min: [-3.0, -3.0, -0.1], max: [3.0, 3.0, 2.0]}
  obstacles:
    - {type: box, name: wall, position: [2.5, 0.0, 1.0], size: [0.2, 4.0, 2.0]}
execution:
  reference: swing
  swing:
    base: [0.0, 0.0, 0.0]                       # x, y (m), yaw (rad)
    arm_posture: [0.0, -1.2, 1.6, -0.4, 1.5708, 0.0]
    omega_max: 0.2                              # rad/s, peak chassis yaw rate
    period_s: 10.0
    duration_s: 15.0
  settle_s: 0.0
  position_tolerance: 0.02                      # m: the glass is held within 2 cm ...
  orientation_tolerance: 0.05                   # rad: ... and within 3 degrees of level
  variants:
    - {name: F3B-P3, arm_controller: f3b, params: {kp: 3.0}}
    - {name: F3B-P1, arm_controller: f3b, params: {kp: 1.0}}
    - {name: FB-P3, arm_controller: fb, params: {kp: 3.0}}
    - {name: FB-P1, arm_controller: fb, params: {kp: 1.0}}
    # F3B-P3 with Table I's N0 = -0.3 as printed (the default's N0 is this platform's delay: docs/eq26.md).
    - {name: F3B-P3-N0-0.3, arm_controller: f3b_table1, params: {kp: 3.0}}
