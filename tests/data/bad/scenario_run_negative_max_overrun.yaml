# expect: line=7 field=execution.max_overrun message=max_overrun must be in [0, 100] (a fraction of the planned duration)
name: negative run overrun
robot: ../good/fixture_manifest.yaml
seed: 1
execution:
  replan_drift_m: 0.05
  max_overrun: -1
