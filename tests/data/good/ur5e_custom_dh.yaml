# ur_ik with an explicit DH table (as from a calibration), here the UR5e's nominal one.
robot:
  name: custom
  urdf: ../../../robots/raigor_ur5e/raigor_ur5e.urdf
  chassis_link: base_link
  arm_base_link: arm_base_link
  ee_link: tool0
plugins:
  - name: ik
    plugin: ur_ik
    kind: ik_solver
    params:
      preset: custom
      dh: [0.1625, -0.425, -0.3922, 0.1333, 0.0997, 0.0996]
