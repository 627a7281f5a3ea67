# expect: line=11 field=plugins[0].kind message=unknown plugin kind 'ik_solvr' (did you mean 'ik_solver'?)
robot:
  name: bad
  urdf: ../../../robots/raigor_ur5e/raigor_ur5e.urdf
  chassis_link: base_link
  arm_base_link: arm_base_link
  ee_link: tool0
plugins:
  - plugin: fixture_ik
    library: fixture_good
    kind: ik_solvr
