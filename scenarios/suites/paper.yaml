# The paper's evaluation: the four simulations of Sec. IV (Table II, the Sec. IV-D sigma_la figure), the
# experiments of Sec. V (Table III: success over seeded trials at three base speeds) and the control ablation
# of Sec. V-C (Table IV). `emma eval --suite paper -o DIR` runs it; docs/evaluation.md.
name: paper
description: EMMa's simulations (Sec. IV), experiments (Sec. V) and control ablation (Sec. V-C)
# The values the paper reports, for DIR/reproduction.md.
paper_values: paper_values.yaml
methods:
  # A row of the tables: a manifest, its controllers (empty: the scenario's execution section) and what they
  # track (reference: plan, EMMa's planned path, the default; task: the task alone, as the paper gives its
  # baselines). A baseline is one more entry here.
  - {name: EMMa, manifest: ../../robots/raigor_ur5e/manifest.yaml}
  # EMMa with F3B at Table I's N0 = -0.3 as printed (the default's N0 is this platform's delay: docs/eq26.md).
  - {name: EMMa Table I N0, manifest: ../../robots/raigor_ur5e/manifest.yaml, arm_controller: f3b_table1}
  # The paper's baselines, each given the task alone: ReDyn, one whole-body reactive QP driving chassis and
  # arm; GP, a whole-body kinematic MPC (Gauss-Newton SQP) driving chassis and arm.
  - {name: ReDyn, manifest: ../../robots/raigor_ur5e/manifest.yaml, base_controller: none, arm_controller: redyn, reference: task}
  - {name: GP, manifest: ../../robots/raigor_ur5e/manifest.yaml, base_controller: none, arm_controller: gp, reference: task}
  # The same controllers on EMMa's plan: they isolate the controllers from the planning.
  - {name: ReDyn on EMMa's plan, manifest: ../../robots/raigor_ur5e/manifest.yaml, base_controller: none, arm_controller: redyn}
  - {name: GP on EMMa's plan, manifest: ../../robots/raigor_ur5e/manifest.yaml, base_controller: none, arm_controller: gp}
entries:
  - {scenario: ../obstacle_aware_grasping.yaml, label: IV-A obstacle-aware grasping, table: simulation}
  - {scenario: ../grasping_during_locomotion.yaml, label: IV-B grasping during locomotion, table: simulation}
  - {scenario: ../inspection_during_locomotion.yaml, label: IV-C inspection during locomotion, table: simulation}
  - {scenario: ../payload_transport.yaml, label: IV-D payload over rugged terrain, table: simulation}
  # Sec. V-A/B experiments: 5 seeded trials at each base speed limit (Table III).
  - {scenario: ../experiments/grasp_easy.yaml, label: V grasping during locomotion (easy), table: experiment, v_max: [0.2, 0.3, 0.5], trials: 5}
  - {scenario: ../experiments/grasp_hard.yaml, label: V grasping during locomotion (hard), table: experiment, v_max: [0.2, 0.3, 0.5], trials: 5}
  - {scenario: ../experiments/inspection_rugged.yaml, label: V inspection on rugged terrain, table: experiment, v_max: [0.2, 0.3, 0.5], trials: 5}
  - {scenario: ../ablation_glass_holding.yaml, label: V-C glass holding, table: ablation}
