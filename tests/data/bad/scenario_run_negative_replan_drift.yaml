# expect: line=6 field=execution.replan_drift_m message=replan_drift_m must be >= 0 (0: never)
name: negative replan drift
robot: ../good/fixture_manifest.yaml
seed: 1
execution:
  replan_drift_m: -0.05
