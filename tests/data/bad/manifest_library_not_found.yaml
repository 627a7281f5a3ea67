# expect: line=10 field=plugins[0].library message=not found on the plugin search path
robot:
  name: bad
  urdf: ../../../robots/raigor_ur5e/raigor_ur5e.urdf
  chassis_link: base_link
  arm_base_link: arm_base_link
  ee_link: tool0
plugins:
  - plugin: fixture_ik
    library: nothing_here
    kind: ik_solver
