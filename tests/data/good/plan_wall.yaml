# A 2 m drive into a wall with a 0.2 m slot on the path's centre line (so the task passes the pre-check; a
# wall across the centre line is a task error, see tests/data/bad/scenario_task_path_through_wall.yaml):
# the 0.88 m chassis cannot pass, so `emma plan` must say infeasible (exit 5), name the collision, and still
# write the best path it found.
name: drive into a wall
robot: ../../../robots/raigor_ur5e/manifest.yaml
world:
  resolution: 0.05
  bounds: {min: [-1.0, -2.0, -0.1], max: [3.0, 2.0, 1.6]}
  obstacles:
    - {type: box, name: wall, position: [1.2, 1.05, 0.75], size: [0.2, 1.9, 1.5]}
    - {type: box, name: wall_right, position: [1.2, -1.05, 0.75], size: [0.2, 1.9, 1.5]}
task:
  base_path:
    line: {from: [0.0, 0.0], to: [2.0, 0.0], step: 0.1}
  arm_posture: [1.957, -1.821, -1.46, -1.431, 1.571, -2.756]
