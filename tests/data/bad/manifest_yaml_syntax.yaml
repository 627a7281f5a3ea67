# expect: line=5 field= message=YAML syntax error
robot:
  name: bad
  urdf: ../../../robots/raigor_ur5e/raigor_ur5e.urdf
 chassis_link: [base_link
