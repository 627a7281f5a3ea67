# The paper's two figures the plant matters most for, to run on each plant (docs/mujoco.md): the Sec. IV-D
# payload transport (Table II's row and the sigma_la figure) with EMMa and the baselines, and the Sec. V-C
# control ablation (Table IV). `emma eval --suite plants -o DIR` on tracked_plant, `... --plant mujoco` on
# mujoco_plant.
name: plants
description: Sec. IV-D and the Sec. V-C ablation, for comparing the kinematic and the MuJoCo plant
paper_values: paper_values.yaml
methods:
  - {name: EMMa, manifest: ../../robots/raigor_ur5e/manifest.yaml}
  - {name: ReDyn, manifest: ../../robots/raigor_ur5e/manifest.yaml, base_controller: none, arm_controller: redyn, reference: task}
  - {name: GP, manifest: ../../robots/raigor_ur5e/manifest.yaml, base_controller: none, arm_controller: gp, reference: task}
entries:
  - {scenario: ../payload_transport.yaml, label: IV-D payload over rugged terrain, table: simulation}
  - {scenario: ../ablation_glass_holding.yaml, label: V-C glass holding, table: ablation}
