# The ablation of the sharding tests, kept short: the glass-holding swing of scenarios/ablation_glass_holding
# for 3 s, with two of its arm controllers.
name: short swing ablation
robot: ../../../robots/raigor_ur5e/manifest.yaml
seed: 5
world:
  resolution: 0.05
  bounds: {min: [-3.0, -3.0, -0.1], max: [3.0, 3.0, 2.0]}
  obstacles:
    - {type: box, name: wall, position: [2.5, 0.0, 1.0], size: [0.2, 4.0, 2.0]}
execution:
  reference: swing
  swing:
    base: [0.0, 0.0, 0.0]
    arm_posture: [0.0, -1.2, 1.6, -0.4, 1.5708, 0.0]
    omega_max: 0.2
    period_s: 10.0
    duration_s: 3.0
  settle_s: 0.0
  position_tolerance: 0.02
  orientation_tolerance: 0.05
  variants:
    - {name: F3B-P3, arm_controller: f3b, params: {kp: 3.0}}
    - {name: FB-P1, arm_controller: fb, params: {kp: 1.0}}
