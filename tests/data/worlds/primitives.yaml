# Separated primitives of every kind at 5 cm, for the ESDF accuracy tests.
name: primitives
robot: ../../../robots/raigor_ur5e/manifest.yaml
seed: 3
world:
  resolution: 0.05
  bounds: {min: [-2.0, -2.0, 0.0], max: [2.0, 2.0, 2.0]}
  obstacles:
    - {name: crate, type: box, position: [-1.0, -1.0, 0.5], rpy: [0.0, 0.0, 0.4], size: [0.6, 0.4, 0.8]}
    - {name: pipe, type: cylinder, position: [1.0, -1.0, 0.8], rpy: [0.3, 0.0, 0.0], radius: 0.2, length: 1.0}
    - {name: ball, type: sphere, position: [1.0, 1.0, 1.2], radius: 0.35}
    - {name: shelf, type: plane, position: [-1.0, 1.0, 1.0], rpy: [0.0, 0.2, 0.0], size: [0.8, 0.6], thickness: 0.1}
