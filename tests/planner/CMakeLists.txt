# The planner pipeline on the real plugins: the path problem's Jacobians, the solver backends against each
# other, the fixed-pose windows of Eq. (13) and the warm start.
add_executable(test_planner test_planner.cpp test_replan.cpp)
target_link_libraries(test_planner PRIVATE emma_kernel emma_warnings GTest::gtest_main)
target_compile_definitions(test_planner PRIVATE EMMA_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_include_directories(test_planner PRIVATE ${PROJECT_SOURCE_DIR}/apps/bench)
add_dependencies(test_planner ur_ik dls_ik tube_envelope esdf emma_costs lm_sparse nlopt_solver
                 nullspace_interpolator)
gtest_discover_tests(test_planner DISCOVERY_TIMEOUT 60)
