# The closed loop on the real plugins: plant, base MPC and F3B together.
add_executable(test_execution test_execution.cpp)
target_link_libraries(test_execution PRIVATE emma_kernel emma_warnings GTest::gtest_main)
target_compile_definitions(test_execution PRIVATE EMMA_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_include_directories(test_execution PRIVATE ${PROJECT_SOURCE_DIR}/apps/bench)
add_dependencies(test_execution ur_ik dls_ik tube_envelope esdf emma_costs lm_sparse nlopt_solver
                 nullspace_interpolator f3b_controller tracked_plant base_mpc)
gtest_discover_tests(test_execution DISCOVERY_TIMEOUT 60)

# Replanning in the closed loop: the stall scenarios to their end, and the run's length limit.
add_executable(test_replan_loop test_replan_loop.cpp)
target_link_libraries(test_replan_loop PRIVATE emma_kernel emma_warnings GTest::gtest_main)
target_compile_definitions(test_replan_loop PRIVATE EMMA_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_include_directories(test_replan_loop PRIVATE ${PROJECT_SOURCE_DIR}/apps/bench)
add_dependencies(test_replan_loop ur_ik dls_ik tube_envelope esdf emma_costs lm_sparse nlopt_solver
                 nullspace_interpolator f3b_controller tracked_plant base_mpc)
gtest_discover_tests(test_replan_loop DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 120)
