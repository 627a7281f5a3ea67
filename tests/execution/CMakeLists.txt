# The closed loop on the real plugins: plant, base MPC and F3B together; test_replan_loop: replanning in it,
# the stall scenarios to their end, and the run's length limit.
foreach(test test_execution test_replan_loop)
  add_executable(${test} ${test}.cpp)
  target_link_libraries(${test} PRIVATE emma_kernel emma_warnings GTest::gtest_main)
  target_compile_definitions(${test} PRIVATE EMMA_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  target_include_directories(${test} PRIVATE ${PROJECT_SOURCE_DIR}/apps/bench)
  add_dependencies(${test} ur_ik dls_ik tube_envelope esdf emma_costs lm_sparse nlopt_solver
                   nullspace_interpolator f3b_controller tracked_plant base_mpc)
  gtest_discover_tests(${test} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 120)
endforeach()
