# expect: line=6 field=execution.faults[0].at_s message=at_s must be >= 0 s
name: fault negative_time
robot: ../good/fixture_manifest.yaml
seed: 1
execution:
  faults: [{kind: mocap_dropout, at_s: -1.0, duration_s: 0.2}]
