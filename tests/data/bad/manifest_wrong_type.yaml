# expect: line=12 field=plugins[0].weight message=expected a finite number, found 'heavy'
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
    weight: heavy
