# A 3 m line at the task's speed with the chassis held for 1.5 s from t = 2 s and replanning at 5 cm of
# drift: the run replans, and `emma run` writes the replanned paths (replans.csv) beside the run's files.
name: stall replan
robot: ../../../robots/raigor_ur5e/manifest.yaml
seed: 1
world:
  resolution: 0.05
  bounds: {min: [-1.0, -2.0, -0.1], max: [5.0, 2.0, 1.5]}
  obstacles:
    - {type: box, name: crate, position: [1.5, 1.5, 0.3], size: [0.3, 0.3, 0.6]}
task:
  base_path:
    line: {from: [0.0, 0.0], to: [3.0, 0.0], step: 0.1}
  arm_posture: [1.957, -1.821, -1.46, -1.431, 1.571, -2.756]
execution:
  settle_s: 1.0
  chassis_stall: {at_s: 2.0, duration_s: 1.5}
  replan_drift_m: 0.05
