name: fixture scenario
robot: fixture_manifest.yaml
seed: 42
plugins:
  ik: {tolerance: 1.0e-3}
