# expect: line=7 field=entries[0].table message=table must be simulation, experiment or ablation
name: bad table
methods:
  - {name: EMMa, manifest: ../../../robots/raigor_ur5e/manifest.yaml}
entries:
  - scenario: ../good/short_inspection.yaml
    table: simulations
