# expect: line=12 field=plugins[0].weight message=only cost plugins take a weight
robot:
  name: bad
  urdf: ../../../robots/raigor_ur5e/raigor_ur5e.urdf
  chassis_link: base_link
  arm_base_link: arm_base_link
  ee_link: tool0
plugins:
  - plugin: fixture_ik
    library: fixture_good
    kind: ik_solver
    weight: 3
