# expect: line=6 field=execution.faults[0].kind message=kind must be sensor_nan, chassis_stall, mocap_dropout, measurement_burst or servo_stuck
name: fault unknown_kind
robot: ../good/fixture_manifest.yaml
seed: 1
execution:
  faults: [{kind: gremlin, at_s: 3.0}]
