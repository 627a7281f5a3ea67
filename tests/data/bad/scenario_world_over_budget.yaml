# expect: line=5 field=world.resolution message=over memory_budget_mb 100
name: bad world
robot: ../../../robots/raigor_ur5e/manifest.yaml
world:
  resolution: 0.002
  bounds: {min: [0, 0, 0], max: [2, 2, 1]}
  memory_budget_mb: 100
