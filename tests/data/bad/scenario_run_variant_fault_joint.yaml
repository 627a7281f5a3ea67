# expect: line=17 field=execution.variants[1].faults[0].joint message=joint 7 is not one of the arm's 6 joints
# A variant's faults are checked against the robot as the section's are: found before planning or running.
name: variant fault on a joint the arm does not have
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
  variants:
    - {name: healthy, faults: []}
    - {name: wrist, faults: [{kind: servo_stuck, at_s: 1.0, joint: 7}]}
