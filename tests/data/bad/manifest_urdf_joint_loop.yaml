# expect: line=4 field=robot.urdf message=joint 'spin' closes a loop: link 'spare' is its own ancestor
robot:
  name: bad
  urdf: ../urdf/joint_loop.urdf
  chassis_link: base_link
  arm_base_link: arm_base_link
  ee_link: tool0
