# The reproduction test's suite: one short scenario under the label of the paper's IV-C, with the paper's
# values beside it.
name: reproduction
description: one short inspection, compared with the paper's IV-C
paper_values: ../../../scenarios/suites/paper_values.yaml
methods:
  - {name: EMMa, manifest: ../../../robots/raigor_ur5e/manifest.yaml}
entries:
  - {scenario: short_inspection.yaml, label: IV-C inspection during locomotion, table: simulation}
