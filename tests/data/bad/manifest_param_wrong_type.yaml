# expect: line=12 field=plugins[0].params.max_iterations message=expected an integer, found '2.5'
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
    params: {max_iterations: 2.5}
