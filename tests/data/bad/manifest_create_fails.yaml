# expect: line=9 field=plugins[0] message=motor bus /dev/can7 not found
robot:
  name: bad
  urdf: ../../../robots/raigor_ur5e/raigor_ur5e.urdf
  chassis_link: base_link
  arm_base_link: arm_base_link
  ee_link: tool0
plugins:
  - plugin: fixture_broken
    library: fixture_create_fails
    kind: controller
