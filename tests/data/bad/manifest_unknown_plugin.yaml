# expect: line=9 field=plugins[0] message=no plugin named 'fixture_nonexistent'
robot:
  name: bad
  urdf: ../../../robots/raigor_ur5e/raigor_ur5e.urdf
  chassis_link: base_link
  arm_base_link: arm_base_link
  ee_link: tool0
plugins:
  - plugin: fixture_nonexistent
    library: fixture_good
    kind: cost
