# A terrain from a CSV of heights (rows: y from 0 up, columns: x), 0.5 m apart.
name: csv heightmap
robot: ../../../robots/raigor_ur5e/manifest.yaml
world:
  resolution: 0.05
  bounds: {min: [0.0, 0.0, -0.2], max: [1.5, 1.0, 0.5]}
  terrain: {origin: [0.0, 0.0], resolution: 0.5, file: heights.csv}
