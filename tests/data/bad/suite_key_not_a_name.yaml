# expect: line=7 field=entries[0] message=a key must be a name, found a list
name: a list as a key
methods:
  - {name: EMMa, manifest: ../../../robots/raigor_ur5e/manifest.yaml}
entries:
  - scenario: ../good/short_inspection.yaml
    ? [table, label]
    : simulation
