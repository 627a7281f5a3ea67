# tube_envelope with two radii for four centre-line segments: refused at load.
robot:
  name: envelope_check
  urdf: ../../../robots/raigor_ur5e/raigor_ur5e.urdf
  chassis_link: base_link
  arm_base_link: arm_base_link
  ee_link: tool0
plugins:
  - name: envelope
    plugin: tube_envelope
    kind: collision_envelope
    params: {radii: [0.1, 0.1]}
