# expect: line=12 field=plugins[0].weight message=a weight must be > 0 and <= 1e12, found 1e308
robot:
  name: bad
  urdf: ../../../robots/raigor_ur5e/raigor_ur5e.urdf
  chassis_link: base_link
  arm_base_link: arm_base_link
  ee_link: tool0
plugins:
  - plugin: fixture_cost
    library: fixture_good
    kind: cost
    weight: 1e308
