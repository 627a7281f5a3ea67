# The runs that judge a reading of Eq. (26) (docs/eq26.md; apps/scripts/eq26_sweep.sh runs it once per
# reading, N0 and plant delay): the control ablation (Table IV), grasping during locomotion (IV-B) and the
# grasping experiments (Table III), with EMMa's controllers as the manifest sets them.
name: eq26_sweep
description: Table IV, IV-B and Table III's grasping cells, for one F3B reading and plant
methods:
  - {name: EMMa, manifest: ../../robots/raigor_ur5e/manifest.yaml}
entries:
  - {scenario: ../ablation_glass_holding.yaml, label: V-C glass holding, table: ablation}
  - {scenario: ../grasping_during_locomotion.yaml, label: IV-B grasping during locomotion, table: simulation}
  - {scenario: ../experiments/grasp_easy.yaml, label: grasp easy, table: experiment, v_max: [0.2, 0.3, 0.5], trials: 5}
  - {scenario: ../experiments/grasp_hard.yaml, label: grasp hard, table: experiment, v_max: [0.2, 0.3, 0.5], trials: 5}
