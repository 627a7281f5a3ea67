# expect: line=3 field=robot.name message=missing required field 'name'
robot:
  urdf: ../../../robots/raigor_ur5e/raigor_ur5e.urdf
  chassis_link: base_link
  arm_base_link: arm_base_link
  ee_link: tool0
