# expect: line=14 field=task.fixed_poses[0] message=out of reach from every waypoint of the base path
name: a viewpoint 2.5 m up, out of the arm's reach from the whole path
robot: ../../../robots/raigor_ur5e/manifest.yaml
world:
  resolution: 0.1
  bounds: {min: [-1.0, -2.0, -0.1], max: [4.0, 2.0, 3.0]}
  obstacles:
    - {type: box, name: shelf, position: [1.5, 1.2, 1.0], size: [1.0, 0.3, 2.0]}
task:
  base_path:
    line: {from: [0.0, 0.0], to: [3.0, 0.0], step: 0.1}
  arm_posture: [1.957, -1.821, -1.46, -1.431, 1.571, -2.756]
  fixed_poses:
    - {position: [1.5, 0.6, 2.5], rpy: [-1.5707963, 0.0, 0.0], first: 14, last: 16}
