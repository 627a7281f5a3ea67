# The baselines' input test: EMMa on its plan, ReDyn and GP on the task alone (the short inspection, once).
name: from the task
description: EMMa on its plan, the baselines on the task
methods:
  - {name: EMMa, manifest: ../../../robots/raigor_ur5e/manifest.yaml}
  - {name: ReDyn, manifest: ../../../robots/raigor_ur5e/manifest.yaml, base_controller: none, arm_controller: redyn, reference: task}
  - {name: GP, manifest: ../../../robots/raigor_ur5e/manifest.yaml, base_controller: none, arm_controller: gp, reference: task}
entries:
  - {scenario: short_inspection.yaml, label: short inspection, table: simulation}
