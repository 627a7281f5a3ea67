# expect: line=15 field=plugins[1].name message=instance name 'solver' is already used at line 9
robot:
  name: bad
  urdf: ../../../robots/raigor_ur5e/raigor_ur5e.urdf
  chassis_link: base_link
  arm_base_link: arm_base_link
  ee_link: tool0
plugins:
  - name: solver
    plugin: fixture_ik
    library: fixture_good
    kind: ik_solver
  - plugin: fixture_cost
    library: fixture_good
    name: solver
    kind: cost
