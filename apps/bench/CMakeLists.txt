find_package(benchmark REQUIRED CONFIG)
find_package(orocos_kdl CONFIG QUIET)

# emma_add_benchmark(<name> <source>): a Google Benchmark binary; KDL (liborocos-kdl-dev, benchmark-only) is
# linked when present, as the reference the ratios are taken against.
function(emma_add_benchmark name source)
  add_executable(${name} ${source})
  target_link_libraries(${name} PRIVATE emma_kernel emma_warnings benchmark::benchmark)
  target_compile_definitions(${name} PRIVATE EMMA_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  if(orocos_kdl_FOUND)
    target_compile_definitions(${name} PRIVATE EMMA_WITH_KDL=1)
    target_include_directories(${name} SYSTEM PRIVATE ${orocos_kdl_INCLUDE_DIRS})
    target_link_libraries(${name} PRIVATE ${orocos_kdl_LIBRARIES})
  endif()
endfunction()

emma_add_benchmark(bench_robot_model bench_robot_model.cpp)
emma_add_benchmark(bench_ik bench_ik.cpp)
add_dependencies(bench_ik ur_ik dls_ik tube_envelope)
find_package(dynamicEDT3D CONFIG REQUIRED)
emma_add_benchmark(bench_world bench_world.cpp)
target_link_libraries(bench_world PRIVATE octomap dynamicedt3d)
add_dependencies(bench_world esdf)
emma_add_benchmark(bench_planner bench_planner.cpp)
add_dependencies(bench_planner ur_ik dls_ik tube_envelope esdf emma_costs lm_sparse nlopt_solver nullspace_interpolator)
# lm_sparse against NLopt and Ceres on the same path problem. Ceres (libceres-dev) is benchmark-only, the
# reference the backend is timed against: without it the binary has the lm_sparse and NLopt cases only.
find_package(Ceres CONFIG QUIET)
emma_add_benchmark(bench_solvers bench_solvers.cpp)
target_sources(bench_solvers PRIVATE bench_solvers_equal_cost.cpp)  # the same binary, one run
add_dependencies(bench_solvers ur_ik dls_ik tube_envelope esdf emma_costs lm_sparse nlopt_solver
                 nullspace_interpolator)
if(Ceres_FOUND)
  target_compile_definitions(bench_solvers PRIVATE EMMA_WITH_CERES=1)
  target_link_libraries(bench_solvers PRIVATE Ceres::ceres)
endif()
emma_add_benchmark(bench_f3b bench_f3b.cpp)
add_dependencies(bench_f3b ur_ik dls_ik tube_envelope esdf emma_costs lm_sparse nlopt_solver nullspace_interpolator
                 f3b_controller)
emma_add_benchmark(bench_plant bench_plant.cpp)
target_sources(bench_plant PRIVATE bench_closed_loop.cpp)  # the closed loop on each plant, same binary
add_dependencies(bench_plant ur_ik dls_ik tube_envelope esdf emma_costs lm_sparse nlopt_solver nullspace_interpolator f3b_controller tracked_plant
                 base_mpc redyn_controller gp_controller)
# The chassis's step responses on each plant, as a markdown table (docs/mujoco.md).
add_executable(chassis_response chassis_response.cpp)
target_link_libraries(chassis_response PRIVATE emma_kernel emma_warnings)
target_compile_definitions(chassis_response PRIVATE EMMA_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_dependencies(chassis_response ur_ik dls_ik tube_envelope esdf emma_costs lm_sparse nlopt_solver nullspace_interpolator
                 f3b_controller tracked_plant base_mpc redyn_controller gp_controller)
if(TARGET mujoco_plant)  # the MuJoCo plant's cases beside tracked_plant's
  add_dependencies(bench_plant mujoco_plant)
  target_compile_definitions(bench_plant PRIVATE EMMA_WITH_MUJOCO=1)
  add_dependencies(chassis_response mujoco_plant)
  target_compile_definitions(chassis_response PRIVATE EMMA_WITH_MUJOCO=1)
endif()
emma_add_benchmark(bench_base_mpc bench_base_mpc.cpp)
add_dependencies(bench_base_mpc base_mpc)
emma_add_benchmark(bench_redyn bench_redyn.cpp)
add_dependencies(bench_redyn ur_ik dls_ik tube_envelope esdf emma_costs lm_sparse nlopt_solver nullspace_interpolator
                 f3b_controller tracked_plant base_mpc redyn_controller)
emma_add_benchmark(bench_gp bench_gp.cpp)
add_dependencies(bench_gp ur_ik dls_ik tube_envelope esdf emma_costs lm_sparse nlopt_solver nullspace_interpolator
                 f3b_controller tracked_plant base_mpc redyn_controller gp_controller)
