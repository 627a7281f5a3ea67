# expect: line=6 field=execution.faults[0].duration_s message=missing required field 'duration_s'
name: fault dropout_without_duration
robot: ../good/fixture_manifest.yaml
seed: 1
execution:
  faults: [{kind: mocap_dropout, at_s: 1.0}]
