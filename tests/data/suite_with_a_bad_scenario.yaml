# A suite with a scenario whose base path drives through a wall: `emma eval` must stop before any run.
name: bad
methods:
  - {name: EMMa, manifest: ../../robots/raigor_ur5e/manifest.yaml}
entries:
  - {scenario: good/short_inspection.yaml, table: simulation}
  - {scenario: bad/scenario_task_path_through_wall.yaml, table: simulation}
