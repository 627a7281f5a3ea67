# Paper Sec. IV-D, transporting a force-sensitive payload over rough ground: the base drives the straight
# line (0, 0) -> (10, 0) in 0.1 m steps with the arm uniformly elbow-up, carrying a payload at the EE; the
# planner keeps the EE path smooth (Eq. 9-10) while debris beside the path is avoided. The pits and uneven
# ground of the paper act on the executed run (the plant); the planner plans the base in SE(2) on
# the nominal ground plane (paper Sec. III-A), so this world holds only the debris. Sizes are chosen here.
name: payload transport
description: Sec. IV-D - 10 m line, elbow-up, payload carried past debris
robot: ../robots/raigor_ur5e/manifest.yaml
seed: 4
# The payload, for the MuJoCo plant (`--plant mujoco`; tracked_plant is kinematic and ignores it): a 2 kg box
# whose centre is 0.1 m beyond the tool.
plugins:
  mujoco: {payload_mass: 2.0, payload_com: [0.0, 0.0, 0.1]}
world:
  resolution: 0.05
  bounds: {min: [-1.0, -2.0, -0.1], max: [11.0, 2.0, 1.6]}
  obstacles:
    - {type: box, name: debris_1, position: [3.0, -1.0, 0.3], size: [0.6, 0.5, 0.6]}
    - {type: box, name: debris_2, position: [6.0, 1.05, 0.4], size: [0.5, 0.5, 0.8]}
    - {type: cylinder, name: pipe, position: [8.0, -1.1, 0.25], radius: 0.25, length: 0.5}
task:
  base_path:
    line: {from: [0.0, 0.0], to: [10.0, 0.0], step: 0.1}
  arm_posture: [1.957, -1.821, -1.46, -1.431, 1.571, -2.756]
  v_max: 0.3
  omega_max: 0.5
  hold_last: true
