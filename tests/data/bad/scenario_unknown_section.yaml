# expect: line=4 field=wrld message=unknown key 'wrld' (did you mean 'world'?)
name: typo in a section
robot: ../good/fixture_manifest.yaml
wrld: {}
