# For the redyn tests: a box 0.29 m ahead of the EE of the ablation's posture (EE at 0.86, 0.13, 0.69 with
# the chassis at the origin) and a wall 0.35 m behind the hull's rear (x = -0.55 m).
name: redyn obstacles
robot: ../../../robots/raigor_ur5e/manifest.yaml
seed: 1
world:
  resolution: 0.05
  bounds: {min: [-1.5, -1.5, -0.1], max: [1.6, 1.5, 1.2]}
  obstacles:
    - {type: box, name: ahead_of_ee, position: [1.25, 0.133, 0.69], size: [0.2, 0.4, 0.3]}
    - {type: box, name: wall_behind, position: [-1.0, 0.0, 0.3], size: [0.2, 3.0, 0.6]}
