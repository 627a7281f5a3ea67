# The sharding and --jobs tests' suite: each kind of run (simulation, seeded trials at two speeds, an
# ablation's variants, a run that replans) with a method on EMMa's plan and one on the task alone, 14 runs
# of a few seconds each, so that four shards each get some.
name: shards
description: every kind of run, short
paper_values: ../../../scenarios/suites/paper_values.yaml
methods:
  - {name: EMMa, manifest: ../../../robots/raigor_ur5e/manifest.yaml}
  - {name: ReDyn, manifest: ../../../robots/raigor_ur5e/manifest.yaml, base_controller: none, arm_controller: redyn, reference: task}
entries:
  - {scenario: short_inspection.yaml, label: IV-C inspection during locomotion, table: simulation}
  - {scenario: short_inspection.yaml, label: short inspection, table: experiment, v_max: [0.3, 0.5], trials: 2}
  - {scenario: run_stall_replan.yaml, label: stall replan, table: simulation}
  - {scenario: short_swing_ablation.yaml, label: V-C glass holding, table: ablation}
