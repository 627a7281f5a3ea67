# expect: line=7 field=world.terrain.resolution message=the terrain would take 195315 MB (25600320001 cells), over memory_budget_mb 2048
name: terrain beyond the budget
robot: ../../../robots/raigor_ur5e/manifest.yaml
world:
  resolution: 0.5
  bounds: {min: [0, 0, 0], max: [4, 4, 2]}
  terrain: {origin: [0, 0], size: [10000, 10000], resolution: 0.0625}
