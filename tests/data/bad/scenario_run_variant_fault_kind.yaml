# expect: line=7 field=execution.variants[0].faults[0].kind message=kind must be sensor_nan, chassis_stall
# A variant's faults are read as the section's: an unknown kind names the variant's entry.
name: variant fault of an unknown kind
robot: ../good/fixture_manifest.yaml
seed: 1
execution:
  variants: [{name: v, faults: [{kind: servo_stuk, at_s: 1.0, joint: 1}]}]
