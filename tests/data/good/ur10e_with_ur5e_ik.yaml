# A UR10e URDF with the UR5e DH preset: ur_ik must refuse it at load (it would give wrong solutions).
robot:
  name: mismatched
  urdf: ../../../robots/raigor_ur10e/raigor_ur10e.urdf
  chassis_link: base_link
  arm_base_link: arm_base_link
  ee_link: tool0
plugins:
  - name: ik
    plugin: ur_ik
    kind: ik_solver
    params: {preset: ur5e}
