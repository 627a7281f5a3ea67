# The obstacle costs alone, with a fine Hessian step for the finite-difference test against an analytic field.
robot:
  name: obstacle_costs
  urdf: ../../../robots/raigor_ur5e/raigor_ur5e.urdf
  chassis_link: base_link
  arm_base_link: arm_base_link
  ee_link: tool0
plugins:
  - name: obstacle_distance
    plugin: obstacle_distance
    library: emma_costs
    kind: cost
    weight: 100
  - name: obstacle_velocity
    plugin: obstacle_velocity
    library: emma_costs
    kind: cost
    weight: 100
    params: {hessian_step: 1.0e-5}
  - name: ee_chord_clearance
    plugin: ee_chord_clearance
    library: emma_costs
    kind: cost
    weight: 100
    params: {samples: 3, reach: 1.0}   # active over the whole test region
