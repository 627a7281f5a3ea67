# expect: line=7 field=robot.ee_link message=link 'tool9' is not in the URDF
robot:
  name: bad
  urdf: ../../../robots/raigor_ur5e/raigor_ur5e.urdf
  chassis_link: base_link
  arm_base_link: arm_base_link
  ee_link: tool9
