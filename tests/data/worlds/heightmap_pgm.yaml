# A terrain from a PGM (top row = largest y), white = max_height, 0.5 m apart.
name: pgm heightmap
robot: ../../../robots/raigor_ur5e/manifest.yaml
world:
  resolution: 0.05
  bounds: {min: [0.0, 0.0, -0.2], max: [1.5, 1.0, 0.5]}
  terrain: {origin: [0.0, 0.0], resolution: 0.5, file: heights.pgm, max_height: 0.2}
