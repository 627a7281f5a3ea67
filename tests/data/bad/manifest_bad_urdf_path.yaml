# expect: line=4 field=robot.urdf message=does not exist
robot:
  name: bad
  urdf: no_such_robot.urdf
  chassis_link: base_link
  arm_base_link: arm_base_link
  ee_link: tool0
