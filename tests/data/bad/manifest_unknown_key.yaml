# expect: line=5 field=robot.chasis_link message=unknown key 'chasis_link' (did you mean 'chassis_link'?)
robot:
  name: bad
  urdf: ../../../robots/raigor_ur5e/raigor_ur5e.urdf
  chasis_link: base_link
  arm_base_link: arm_base_link
  ee_link: tool0
