# expect: line=6 field=execution.faults[0].joint message=joint must be an arm joint, 1 .. 12
name: fault servo_joint
robot: ../good/fixture_manifest.yaml
seed: 1
execution:
  faults: [{kind: servo_stuck, at_s: 3.0, joint: 0}]
