# expect: line=4 field=robot.urdf message=the URDF does not parse
robot:
  name: bad
  urdf: ../urdf/broken.urdf
  chassis_link: base_link
  arm_base_link: arm_base_link
  ee_link: tool0
