# expect: line=7 field=robot.ee_link message=no serial chain from 'left_base' to 'right_tip'
robot:
  name: bad
  urdf: ../urdf/branching.urdf
  chassis_link: base_link
  arm_base_link: left_base
  ee_link: right_tip
