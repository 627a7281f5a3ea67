# expect: line=5 field=plugins.ikk message=has no plugin instance 'ikk' (did you mean 'ik'?)
name: override of an unknown instance
robot: ../good/fixture_manifest.yaml
plugins:
  ikk: {tolerance: 0.1}
