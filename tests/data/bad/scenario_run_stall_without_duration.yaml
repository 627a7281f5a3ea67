# expect: line=6 field=execution.chassis_stall.duration_s message=missing required field 'duration_s'
name: chassis stall without its duration
robot: ../good/fixture_manifest.yaml
seed: 1
execution:
  chassis_stall: {at_s: 3.0}
