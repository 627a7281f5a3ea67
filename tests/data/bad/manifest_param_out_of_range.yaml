# expect: line=13 field=plugins[0].params.tolerance message=5 is out of range [0, 1] m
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
    params:
      tolerance: 5
