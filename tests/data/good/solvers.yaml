# The solver backends alone, with tolerances tight enough to compare their optima (tests).
robot:
  name: solver_test_robot
  urdf: ../../../robots/raigor_ur5e/raigor_ur5e.urdf
  chassis_link: base_link
  arm_base_link: arm_base_link
  ee_link: tool0
plugins:
  - name: lm
    plugin: lm_sparse
    kind: solver
    params: {max_iterations: 500, function_tolerance: 1.0e-14, gradient_tolerance: 1.0e-12, step_tolerance: 1.0e-14}
  - name: nlopt
    plugin: nlopt
    library: nlopt_solver
    kind: solver
    params: {ftol_rel: 1.0e-15, xtol_rel: 1.0e-15, max_evaluations: 200000, max_rounds: 200}
