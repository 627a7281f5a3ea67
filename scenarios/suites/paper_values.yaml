# The values the paper reports, transcribed from its LaTeX source, for `emma eval` to set beside ours
# (DIR/reproduction.md). `entry` is the paper suite's label of the same experiment; rows are the paper's
# methods ("Ours" is EMMa) or the ablation's controllers. Smaller is better for every metric. The metric
# definitions on our side: docs/metrics.md.
paper: "EMMa: End-Effector Stability-Oriented Mobile Manipulation for Tracked Rescue Robots"
units: {sigma_la: m/s^2, sigma_aa: rad/s^2, kappa_max: 1/m, p_max: m, v_mean: m/s, v_max: m/s, a_mean: m/s^2,
        a_max: m/s^2}
figures:
  - name: Sec. IV-A obstacle-aware grasping
    entry: IV-A obstacle-aware grasping
    kind: outcome
    rows: {EMMa: success, ReDyn: failure, GP: failure}
    note: The text and Fig. 7 only (no numbers); ReDyn's arm and GP's arm (stuck elbow-down) hit the platform
  - name: Table II, grasp during locomotion
    entry: IV-B grasping during locomotion
    kind: metrics
    metrics: [sigma_la, sigma_aa, kappa_max]
    rows:
      EMMa: [1.090, 1.658, 142.2]
      ReDyn: [1.358, 2.837, 349.4]
      GP: [1.434, 1.814, 88.6]
  - name: Table II, inspect during locomotion
    entry: IV-C inspection during locomotion
    kind: metrics
    metrics: [sigma_la, sigma_aa, kappa_max]
    rows:
      EMMa: [1.726, 1.500, 44.8]
      ReDyn: [1.555, 1.642, 133.2]
      GP: [2.914, 3.838, 177.6]
  - name: Sec. IV-D sigma_la, payload over rugged terrain
    entry: IV-D payload over rugged terrain
    kind: metrics
    metrics: [sigma_la]
    rows: {EMMa: [2.354], ReDyn: [3.422], GP: [3.772]}
    note: The text gives the average sigma_la only (no sigma_aa or kappa_max)
  - name: Table III, easy scene
    entry: V grasping during locomotion (easy)
    kind: success_rate
    v_max: [0.2, 0.3, 0.5]
    trials: 5
    rows:
      EMMa: [100, 100, 100]
      ReDyn: [100, 80, 0]
      GP: [100, 40, 20]
    note: Success rate in %, five trials per cell; the columns are base speed limits v_max <= 0.2, 0.3, 0.5 m/s
  - name: Table III, hard scene
    entry: V grasping during locomotion (hard)
    kind: success_rate
    v_max: [0.2, 0.3, 0.5]
    trials: 5
    rows:
      EMMa: [100, 60, 40]
      ReDyn: [0, 0, 0]
      GP: [0, 0, 0]
    note: Success rate in %, five trials per cell
  - name: Sec. V-B inspection on rugged terrain
    entry: V inspection on rugged terrain
    kind: outcome
    v_max: [0.3]
    rows: {EMMa: success, ReDyn: failure, GP: success}
    note: >-
      The text only (no numbers, trials not counted): the chassis limited to 0.3 m/s; ReDyn consistently
      failed to inspect the second target, GP inspected both but slowly
  - name: Table IV, control ablation
    entry: V-C glass holding
    kind: ablation
    metrics: [p_max, v_mean, v_max, a_mean, a_max]
    rows:
      F3B-P3: [0.0169, 0.0097, 0.0326, 0.0525, 0.2382]
      F3B-P1: [0.0236, 0.0120, 0.0407, 0.0596, 0.3041]
      FB-P3: [0.0521, 0.0147, 0.0651, 0.0747, 0.5472]
      FB-P1: [0.2052, 0.0424, 0.1210, 0.0932, 0.3130]
    ratios: [[F3B-P3, FB-P3], [F3B-P1, FB-P1], [F3B-P3, F3B-P1], [FB-P3, FB-P1]]
    note: A real-robot experiment in the paper (base yaw swing 0.2 rad/s, period 10 s, 15 s); ours in simulation
plots_only:
  - "Fig. 8 (a-d), 9: executed EE trajectories of the four simulations"
  - "Fig. 12, 13: executed EE trajectories and EE states of the experiments"
  - "Fig. 14-16: the ablation's motion traces, EE trajectories (top view), EE velocity and acceleration"
  - "Sec. IV-A: sigma_la, sigma_aa and kappa_max of obstacle-aware grasping are not reported"
