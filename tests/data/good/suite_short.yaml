# The end-to-end test's suite: one short scenario, one method, two seeded trials.
name: short
description: one short inspection, two trials
methods:
  - {name: EMMa, manifest: ../../../robots/raigor_ur5e/manifest.yaml}
entries:
  - {scenario: short_inspection.yaml, label: short inspection, table: experiment, trials: 2}
  - {scenario: short_inspection.yaml, label: short inspection (simulation), table: simulation}
