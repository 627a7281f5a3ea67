# expect: line=6 field=execution.faults[0].duration_s message=unknown key
name: fault key_of_another_kind
robot: ../good/fixture_manifest.yaml
seed: 1
execution:
  faults: [{kind: servo_stuck, at_s: 1.0, joint: 2, duration_s: 0.2}]
