# expect: line=5 field=plugins.ik.tolerance message=-1 is out of range [0, 1] m
name: override out of range
robot: ../good/fixture_manifest.yaml
plugins:
  ik: {tolerance: -1}
