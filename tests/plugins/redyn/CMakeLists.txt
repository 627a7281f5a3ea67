add_executable(test_redyn test_redyn.cpp)
target_link_libraries(test_redyn PRIVATE emma_kernel emma_warnings GTest::gtest_main)
target_include_directories(test_redyn PRIVATE ${PROJECT_SOURCE_DIR}/tests/support)
target_compile_definitions(test_redyn PRIVATE EMMA_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_dependencies(test_redyn ur_ik dls_ik tube_envelope esdf emma_costs lm_sparse nlopt_solver
                 nullspace_interpolator f3b_controller tracked_plant base_mpc redyn_controller)
gtest_discover_tests(test_redyn DISCOVERY_TIMEOUT 60)
