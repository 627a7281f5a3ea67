# A short inspection for the end-to-end test of `emma eval`: 3 m of straight line beside a wall, the camera
# held 0.6 m to the right of the line at 0.9 m (the side the arm posture carries the EE on), looking at the
# wall, over three waypoints while the base moves. Success: the run ends, no collision, the camera within 2 cm and 0.05 rad over the window.
name: short inspection
robot: ../../../robots/raigor_ur5e/manifest.yaml
seed: 7
world:
  resolution: 0.05
  bounds: {min: [-1.0, -2.5, -0.1], max: [4.0, 1.0, 1.6]}
  obstacles:
    - {type: box, name: wall, position: [1.5, -1.9, 0.8], size: [4.0, 0.2, 1.6]}
task:
  base_path:
    line: {from: [0.0, 0.0], to: [3.0, 0.0], step: 0.1}
  arm_posture: [1.957, -1.821, -1.46, -1.431, 1.571, -2.756]
  v_max: 0.3
  fixed_poses:
    - {position: [1.5, -0.6, 0.9], rpy: [1.5707963, 0.0, 0.0], first: 14, last: 16}
execution:
  position_tolerance: 0.02
  orientation_tolerance: 0.05
