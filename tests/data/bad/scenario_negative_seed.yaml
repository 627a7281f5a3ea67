# expect: line=4 field=seed message=expected a non-negative integer
name: negative seed
robot: ../good/fixture_manifest.yaml
seed: -3
