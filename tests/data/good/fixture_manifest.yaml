# A manifest using the test-only fixture plugins (EMMA_PLUGIN_PATH points at them in the tests).
robot:
  name: fixture_robot
  urdf: ../../../robots/raigor_ur5e/raigor_ur5e.urdf
  chassis_link: base_link
  arm_base_link: arm_base_link
  ee_link: tool0
plugins:
  - name: ik
    plugin: fixture_ik
    library: fixture_good
    kind: ik_solver
    params:
      tolerance: 1.0e-6
      mode: exact
      weights: [1, 2, 3]
  - name: cost
    plugin: fixture_cost
    library: fixture_good
    kind: cost
    weight: 50
    params: {scale: 2.0}
  - name: later
    plugin: not_built_yet
    kind: controller
    enabled: false
