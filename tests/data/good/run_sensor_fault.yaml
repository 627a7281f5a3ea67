# A short ablation-style hold (3 s of yaw swing) with the motion-capture base pose turning NaN at t = 1 s:
# the arm controller must stop the arm that tick and the run's files must be complete up to it.
name: sensor fault
robot: ../../../robots/raigor_ur5e/manifest.yaml
seed: 1
world:
  resolution: 0.05
  bounds: {min: [-2.0, -2.0, -0.1], max: [2.0, 2.0, 1.5]}
  obstacles:
    - {type: box, name: crate, position: [1.6, 0.0, 0.3], size: [0.3, 0.3, 0.6]}
execution:
  reference: swing
  swing: {base: [0.0, 0.0, 0.0], arm_posture: [0.0, -1.2, 1.6, -0.4, 1.5708, 0.0], duration_s: 3.0}
  settle_s: 0.0
  sensor_fault: {signal: base_pose, at_s: 1.0}
