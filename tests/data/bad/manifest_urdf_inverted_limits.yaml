# expect: line=4 field=robot.urdf message=joint 'elbow' has its lower limit 1.500000 above its upper limit -1.500000
robot:
  name: bad
  urdf: ../urdf/inverted_limits.urdf
  chassis_link: base_link
  arm_base_link: arm_base_link
  ee_link: tool0
