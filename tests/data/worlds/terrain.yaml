# Parametric terrain: a pit, a bump and a ramp on flat ground, plus one box.
name: terrain
robot: ../../../robots/raigor_ur5e/manifest.yaml
world:
  resolution: 0.05
  bounds: {min: [-1.0, -1.0, -0.5], max: [5.0, 1.0, 1.0]}
  terrain:
    origin: [-1.0, -1.0]
    size: [6.0, 2.0]
    resolution: 0.05
    base_height: 0.0
    features:
      - {type: pit, center: [1.0, 0.0], radius: 0.4, depth: 0.2}
      - {type: bump, center: [2.5, 0.0], radius: 0.3, height: 0.1}
      - {type: ramp, start: [3.5, 0.0], end: [4.5, 0.0], width: 1.0, height: 0.3}
  obstacles:
    - {type: box, position: [0.0, 0.5, 0.25], size: [0.2, 0.2, 0.5]}
