# expect: line=9 field=plugins[0] message=must exceed floor
robot:
  name: bad
  urdf: ../../../robots/raigor_ur5e/raigor_ur5e.urdf
  chassis_link: base_link
  arm_base_link: arm_base_link
  ee_link: tool0
plugins:
  - name: chord
    plugin: ee_chord_clearance
    library: emma_costs
    kind: cost
    weight: 100
    params: {reach: 0.005}   # below the default floor of 0.01 m
